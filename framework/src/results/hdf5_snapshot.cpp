// /snapshots/<NNNNN>: particles and the touching particle-particle contacts of the last
// step (and, when asked, the wall contacts), plus the XDMF index ParaView opens
// (snapshots.xdmf).
#include <cmath>
#include <algorithm>
#include <cstdio>

#include "grainlab/component.hpp"
#include "grainlab/errors.hpp"
#include "grainlab/state.hpp"
#include "hdf5_impl.hpp"

namespace grainlab {

namespace {

// Three SoA components into one N x 3 row-major block.
std::vector<double> interleave(const std::vector<double>& a, const std::vector<double>& b,
                               const std::vector<double>& c) {
  std::vector<double> out(3 * a.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    out[3 * k] = a[k];
    out[3 * k + 1] = b[k];
    out[3 * k + 2] = c[k];
  }
  return out;
}

void require_size(const std::vector<double>& v, std::size_t n, const char* name) {
  if (v.size() != n)
    throw RunError(std::string("snapshot: particle array '") + name + "' has " +
                   std::to_string(v.size()) + " entries, expected " + std::to_string(n));
}

void require_span(std::size_t have, std::size_t n, const char* name) {
  if (have < n)
    throw RunError(std::string("snapshot: contact batch column '") + name + "' has " +
                   std::to_string(have) + " entries, batch size is " + std::to_string(n));
}

// Touching particle-particle contacts, gathered from the batch (all candidate pairs).
struct TouchingContacts {
  std::vector<std::int64_t> i_id, j_id, nodes;  // nodes: M x 2 row indices (XDMF lines)
  std::vector<double> fn, point, force;          // point, force: M x 3
  std::size_t size() const { return fn.size(); }
};

TouchingContacts touching_contacts(const ContactBatch& b, const Particles& p) {
  TouchingContacts c;
  const std::size_t n = b.n;
  if (n == 0) return c;
  require_span(b.i.size(), n, "i");
  require_span(b.j.size(), n, "j");
  require_span(b.nx.size(), n, "nx");
  require_span(b.ny.size(), n, "ny");
  require_span(b.nz.size(), n, "nz");
  require_span(b.overlap.size(), n, "overlap");
  require_span(b.fn.size(), n, "fn");
  const bool has_ft = !b.ftx.empty();
  if (has_ft) {
    require_span(b.ftx.size(), n, "ftx");
    require_span(b.fty.size(), n, "fty");
    require_span(b.ftz.size(), n, "ftz");
  }
  const std::size_t np = p.size();
  for (std::size_t k = 0; k < n; ++k) {
    if (!(b.overlap[k] > 0)) continue;
    const std::size_t i = b.i[k], j = b.j[k];
    if (i >= np || j >= np)
      throw RunError("snapshot: contact " + std::to_string(k) + " joins particles " +
                     std::to_string(i) + " and " + std::to_string(j) + " but there are only " +
                     std::to_string(np));
    const double nx = b.nx[k], ny = b.ny[k], nz = b.nz[k];
    // n points from j to i, so the contact point sits r_i - overlap/2 from i's centre
    // against n.
    const double d = p.radius[i] - 0.5 * b.overlap[k];
    const double fn = b.fn[k];
    const double ftx = has_ft ? b.ftx[k] : 0, fty = has_ft ? b.fty[k] : 0,
                 ftz = has_ft ? b.ftz[k] : 0;
    c.i_id.push_back(p.id[i]);
    c.j_id.push_back(p.id[j]);
    c.nodes.push_back(static_cast<std::int64_t>(i));
    c.nodes.push_back(static_cast<std::int64_t>(j));
    c.fn.push_back(fn);
    c.point.insert(c.point.end(), {p.x[i] - d * nx, p.y[i] - d * ny, p.z[i] - d * nz});
    c.force.insert(c.force.end(), {fn * nx + ftx, fn * ny + fty, fn * nz + ftz});
  }
  return c;
}

}  // namespace

void Hdf5Recorder::snapshot(const SimState& s, const std::string& label) {
  h5::QuietErrors quiet;
  const hid_t f = impl_->file.get();
  const Particles& p = s.particles;
  const std::size_t n = p.size();
  require_size(p.x, n, "x"), require_size(p.y, n, "y"), require_size(p.z, n, "z");
  require_size(p.vx, n, "vx"), require_size(p.vy, n, "vy"), require_size(p.vz, n, "vz");
  require_size(p.wx, n, "wx"), require_size(p.wy, n, "wy"), require_size(p.wz, n, "wz");
  require_size(p.fx, n, "fx"), require_size(p.fy, n, "fy"), require_size(p.fz, n, "fz");
  require_size(p.radius, n, "radius");
  TouchingContacts c = touching_contacts(s.pp, p);  // validate before writing anything

  const std::size_t index = impl_->next_snapshot;
  char name[32];
  std::snprintf(name, sizeof name, "%05zu", index);
  const std::string base = std::string("/snapshots/") + name;

  // ids, 5 vectors, 2 scalars, the vertices; per contact 2 ids, 2 vectors, fn, 2 nodes
  // (and per wall contact, when stored: particle, wall, point, fn, force, vertex)
  impl_->reserve(n * 19 * sizeof(double) + c.size() * 11 * sizeof(double) +
                     (impl_->wall_contacts ? s.pw.n * 10 * sizeof(double) : 0),
                 base);
  impl_->guard(base, [&] {
    std::vector<double> fmag(n);
    for (std::size_t k = 0; k < n; ++k)
      fmag[k] = std::sqrt(p.fx[k] * p.fx[k] + p.fy[k] * p.fy[k] + p.fz[k] * p.fz[k]);
    std::vector<std::int64_t> vertices(n);
    for (std::size_t k = 0; k < n; ++k) vertices[k] = static_cast<std::int64_t>(k);

    auto put = [&](const std::string& rel, const std::vector<double>& v, std::vector<std::size_t> shape) {
      h5::write_dataset(f, base + "/" + rel, H5T_NATIVE_DOUBLE, v.data(), shape);
    };
    auto put_int = [&](const std::string& rel, const std::vector<std::int64_t>& v,
                       std::vector<std::size_t> shape) {
      h5::write_dataset(f, base + "/" + rel, H5T_NATIVE_INT64, v.data(), shape);
    };
    put_int("id", p.id, {n});
    put("position", interleave(p.x, p.y, p.z), {n, 3});
    put("radius", p.radius, {n});
    put("velocity", interleave(p.vx, p.vy, p.vz), {n, 3});
    put("omega", interleave(p.wx, p.wy, p.wz), {n, 3});
    put("force", interleave(p.fx, p.fy, p.fz), {n, 3});
    put("force_magnitude", fmag, {n});
    put_int("xdmf_vertices", vertices, {n});  // Polyvertex connectivity 0..N-1 for ParaView

    const std::size_t m = c.size();
    put_int("contacts/i", c.i_id, {m});
    put_int("contacts/j", c.j_id, {m});
    put("contacts/fn", c.fn, {m});
    put("contacts/point", c.point, {m, 3});
    put("contacts/force", c.force, {m, 3});
    put_int("contacts/nodes", c.nodes, {m, 2});

    // The fluid's cell fields of its last coupling (FluidSolver::write_fields), before the
    // attributes that mark the snapshot complete and before the XDMF index that describes them.
    SnapshotRecord rec{name, s.time, label, n, m};
    if (impl_->wall_contacts) rec.wall_contacts = long(write_wall_contacts(f, base, s));
    if (const auto* fluid = dynamic_cast<const FluidSolver*>(s.fluid)) {
      fluid->write_fields(s, *this, base + "/fluid");
      read_fluid_record(f, rec);
    }

    h5::Handle g = h5::require_group(f, base);
    h5::write_attr(g.get(), "time", s.time);
    h5::write_attr(g.get(), "step", std::int64_t{s.step});
    h5::write_attr(g.get(), "stage", s.stage);
    h5::write_attr(g.get(), "label", label);
    h5::write_attr(g.get(), "particles", static_cast<std::int64_t>(n));
    if (rec.wall_contacts >= 0) h5::write_attr(g.get(), "wall_contacts", std::int64_t{rec.wall_contacts});
    h5::write_attr(g.get(), "contacts", static_cast<std::int64_t>(m));  // last: complete

    impl_->snapshots.push_back(rec);
    impl_->next_snapshot = index + 1;
    impl_->sync();  // the XDMF below must only point at data that is on disk
    impl_->xdmf.write(impl_->dir, "results.h5", impl_->snapshots);
  });
}

std::size_t Hdf5Recorder::snapshot_count() const { return impl_->snapshots.size(); }

void Hdf5Recorder::set_snapshot_wall_contacts(bool on) { impl_->wall_contacts = on; }

void Hdf5Recorder::Impl::load_snapshot_records() {
  snapshots.clear();
  if (!h5::exists(file.get(), "/snapshots")) return;
  std::vector<std::string> names;
  h5::Handle g = h5::require_group(file.get(), "/snapshots");
#if H5_VERSION_GE(1, 12, 0)
  auto collect = [](hid_t, const char* nm, const H5L_info2_t*, void* out) -> herr_t {
    static_cast<std::vector<std::string>*>(out)->emplace_back(nm);
    return 0;
  };
  h5::check(H5Literate2(g.get(), H5_INDEX_NAME, H5_ITER_INC, nullptr, collect, &names),
            "list /snapshots");
#else
  auto collect = [](hid_t, const char* nm, const H5L_info_t*, void* out) -> herr_t {
    static_cast<std::vector<std::string>*>(out)->emplace_back(nm);
    return 0;
  };
  h5::check(H5Literate(g.get(), H5_INDEX_NAME, H5_ITER_INC, nullptr, collect, &names),
            "list /snapshots");
#endif
  for (auto& nm : names) {
    // Names are the 5-digit indices this writer made; anything else is not ours.
    if (nm.empty() || nm.find_first_not_of("0123456789") != std::string::npos) continue;
    next_snapshot = std::max(next_snapshot, static_cast<std::size_t>(std::stoul(nm)) + 1);
    const std::string base = "/snapshots/" + nm;
    // A snapshot cut short by a kill (no 'contacts' attribute, written last) is ignored.
    h5::Handle sg = h5::require_group(file.get(), base);
    if (!h5::has_attr(sg.get(), "contacts")) continue;
    SnapshotRecord r;
    r.group = nm;
    r.time = h5::read_attr_double(sg.get(), "time");
    r.label = h5::read_attr_string(sg.get(), "label");
    r.particles = static_cast<std::size_t>(h5::read_attr_double(sg.get(), "particles"));
    r.contacts = static_cast<std::size_t>(h5::read_attr_double(sg.get(), "contacts"));
    if (h5::has_attr(sg.get(), "wall_contacts"))
      r.wall_contacts = static_cast<long>(h5::read_attr_double(sg.get(), "wall_contacts"));
    read_fluid_record(file.get(), r);
    snapshots.push_back(r);
  }
}

}  // namespace grainlab
