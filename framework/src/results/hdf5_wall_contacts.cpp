// /snapshots/<k>/wall_contacts (outputs/snapshot_wall_contacts): the touching particle-wall
// contacts of the last step, one row each, at the foot of the particle's centre on the
// plane (docs/results.md). ParaView draws them as points carrying the force (xdmf_writer.cpp).
#include <string>
#include <vector>

#include "grainlab/errors.hpp"
#include "grainlab/state.hpp"
#include "hdf5_impl.hpp"

namespace grainlab {

std::size_t write_wall_contacts(hid_t f, const std::string& base, const SimState& s) {
  const ContactBatch& b = s.pw;
  const Particles& p = s.particles;
  const auto& W = s.walls.list;
  std::vector<std::int64_t> particle, wall, vertices;
  std::vector<double> fn, point, force;
  const bool has_ft = !b.ftx.empty();
  for (std::size_t k = 0; k < b.n; ++k) {
    if (!(b.overlap[k] > 0)) continue;
    const std::size_t i = b.i[k], j = b.j[k];
    if (i >= p.size() || j >= W.size())
      throw RunError("snapshot: wall contact " + std::to_string(k) + " joins particle " + std::to_string(i) +
                     " and wall " + std::to_string(j) + " of " + std::to_string(p.size()) + " and " +
                     std::to_string(W.size()));
    const double nx = b.nx[k], ny = b.ny[k], nz = b.nz[k];
    const double d = p.radius[i] - b.overlap[k];  // centre to plane
    const double ftx = has_ft ? b.ftx[k] : 0, fty = has_ft ? b.fty[k] : 0, ftz = has_ft ? b.ftz[k] : 0;
    vertices.push_back(std::int64_t(particle.size()));
    particle.push_back(p.id[i]);
    wall.push_back(std::int64_t(j));
    fn.push_back(b.fn[k]);
    point.insert(point.end(), {p.x[i] - d * nx, p.y[i] - d * ny, p.z[i] - d * nz});
    force.insert(force.end(), {b.fn[k] * nx + ftx, b.fn[k] * ny + fty, b.fn[k] * nz + ftz});
  }
  const std::size_t m = fn.size();
  const std::string g = base + "/wall_contacts/";
  h5::write_dataset(f, g + "particle", H5T_NATIVE_INT64, particle.data(), {m});
  h5::write_dataset(f, g + "wall", H5T_NATIVE_INT64, wall.data(), {m});
  h5::write_dataset(f, g + "fn", H5T_NATIVE_DOUBLE, fn.data(), {m});
  h5::write_dataset(f, g + "point", H5T_NATIVE_DOUBLE, point.data(), {m, 3});
  h5::write_dataset(f, g + "force", H5T_NATIVE_DOUBLE, force.data(), {m, 3});
  h5::write_dataset(f, g + "xdmf_vertices", H5T_NATIVE_INT64, vertices.data(), {m});
  // the wall index's names, in order (comma-separated; wall names hold no commas in practice)
  std::string names;
  for (const auto& w : W) names += (names.empty() ? "" : ",") + w.name;
  h5::Handle grp = h5::require_group(f, base + "/wall_contacts");
  h5::write_attr(grp.get(), "wall_names", names);
  return m;
}

}  // namespace grainlab
