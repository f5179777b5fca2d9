// The particle side of the field solvers' coupling (field_coupling.hpp).
#include "grainlab/fluid/field_coupling.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "grainlab/binary_arrays.hpp"
#include "grainlab/errors.hpp"
#include "grainlab/fluid/number_text.hpp"
#include "grainlab/mesh/fields.hpp"

namespace grainlab::fluid {

const SolidCells& FieldCoupling::gather(SimState& s, const DragLaw& drag, double rho_f, double mu_f,
                                        const CellVector* u_f) {
  const bool first = !mesh_;
  if (first) mesh_.emplace(mesh::StructuredMesh::between_walls(n_, s.walls, who_));
  else mesh_->move_to(s.walls);
  const mesh::StructuredMesh& m = *mesh_;
  const Particles& P = s.particles;
  const std::size_t np = P.size(), nc = m.cells();
  mesh::particle_cells(m, mesh::spheres_of(P), mesh::Weights::Exact, table_);

  ap_.resize(nc);
  mesh::solid_fraction(m, table_, ap_);
  // a_f of the last coupling (on the mesh then) is this interval's start.
  if (solid_.af.size() == nc) solid_.af_old.swap(solid_.af);
  solid_.af.resize(nc);
  for (std::size_t c = 0; c < nc; ++c) {
    solid_.af[c] = 1 - ap_[c];
    // A cell inside one grain has a_f = 0 up to the overlap sums' round-off (1e-13).
    if (!(solid_.af[c] > 1e-9) || !(solid_.af[c] <= 1)) {
      const auto ijk = m.ijk(c);
      throw RunError(who_ + "/params/cells: cell (" + std::to_string(ijk[0]) + ", " + std::to_string(ijk[1]) +
                     ", " + std::to_string(ijk[2]) + ") has fluid fraction " + number(solid_.af[c]) +
                     " at step " + std::to_string(s.step) +
                     ", outside (0, 1]; use fewer, larger cells (a cell must hold pore space)");
    }
  }
  if (first || solid_.af_old.size() != nc) solid_.af_old = solid_.af;
  for (int d = 0; d < 3; ++d) solid_.vs[d].resize(nc);
  mesh::mean_velocity(m, table_, P.vx, P.vy, P.vz, solid_.vs[0], solid_.vs[1], solid_.vs[2]);

  // Drag law inputs per piece: its cell's a_f, its grain's diameter, the slip against the
  // fluid's last velocity (or the cell's mean solid velocity before there is one).
  const std::size_t ne = table_.cell.size();
  e_af_.resize(ne), e_d_.resize(ne), e_slip_.resize(ne), e_beta_.resize(ne), e_k_.resize(ne);
  const CellVector& u = u_f && (*u_f)[0].size() == nc ? *u_f : solid_.vs;
  // Every loop below writes its own item (piece, cell, grain) from a fixed-order sum:
  // the threads change no bit.
  const std::ptrdiff_t npi = std::ptrdiff_t(np), nci = std::ptrdiff_t(nc), nei = std::ptrdiff_t(ne);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t pi = 0; pi < npi; ++pi) {
    const std::size_t p = std::size_t(pi);
    for (std::size_t e = table_.first[p]; e < table_.first[p + 1]; ++e) {
      const std::size_t c = table_.cell[e];
      const double sx = u[0][c] - P.vx[p], sy = u[1][c] - P.vy[p], sz = u[2][c] - P.vz[p];
      e_af_[e] = solid_.af[c];
      e_d_[e] = 2 * P.radius[p];
      e_slip_[e] = std::sqrt(sx * sx + sy * sy + sz * sz);
    }
  }
  drag.beta(DragInput{e_af_, e_d_, e_slip_, rho_f, mu_f}, e_beta_);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t ei = 0; ei < nei; ++ei) {
    const std::size_t e = std::size_t(ei);
    const double v = table_.volume[e];
    e_k_[e] = v > 0 ? v * e_beta_[e] / ap_[table_.cell[e]] : 0.0;
  }
  // B and S per cell, each summed over the cell's pieces in particle order.
  solid_.B.resize(nc);
  for (int d = 0; d < 3; ++d) solid_.S[d].resize(nc);
  const auto& V = m.volumes();
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t ci = 0; ci < nci; ++ci) {
    const std::size_t c = std::size_t(ci);
    double b = 0, sx = 0, sy = 0, sz = 0;
    for (std::size_t q = table_.cell_first[c]; q < table_.cell_first[c + 1]; ++q) {
      const std::size_t e = table_.by_cell[q], p = table_.owner[e];
      b += e_k_[e];
      sx += e_k_[e] * P.vx[p], sy += e_k_[e] * P.vy[p], sz += e_k_[e] * P.vz[p];
    }
    solid_.B[c] = b / V[c];
    solid_.S[0][c] = sx / V[c], solid_.S[1][c] = sy / V[c], solid_.S[2][c] = sz / V[c];
  }
  coef_.assign(np, 0.0);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t pi = 0; pi < npi; ++pi)
    for (std::size_t e = table_.first[std::size_t(pi)]; e < table_.first[std::size_t(pi) + 1]; ++e)
      coef_[std::size_t(pi)] += e_k_[e];
  return solid_;
}

std::array<double, 3> FieldCoupling::apply(SimState& s, const FluidCells& f, bool gradp_force) {
  Particles& P = s.particles;
  const std::size_t np = P.size();
  ParticleField& ext = P.field(kExternalForce, 3);
  double *FX = ext.columns[0].data(), *FY = ext.columns[1].data(), *FZ = ext.columns[2].data();
  std::array<double, 3> total{0, 0, 0};
  const std::ptrdiff_t npi = std::ptrdiff_t(np);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t pi = 0; pi < npi; ++pi) {
    const std::size_t p = std::size_t(pi);
    double F[3] = {0, 0, 0};
    for (std::size_t e = table_.first[p]; e < table_.first[p + 1]; ++e) {
      const std::size_t c = table_.cell[e];
      const double k = e_k_[e];
      F[0] += k * (f.u[0][c] - P.vx[p]);
      F[1] += k * (f.u[1][c] - P.vy[p]);
      F[2] += k * (f.u[2][c] - P.vz[p]);
      if (gradp_force) {
        const double v = table_.volume[e];
        F[0] -= v * f.gradp[0][c], F[1] -= v * f.gradp[1][c], F[2] -= v * f.gradp[2][c];
      }
    }
    FX[p] = F[0], FY[p] = F[1], FZ[p] = F[2];
  }
  for (std::size_t p = 0; p < np; ++p) {  // in particle order: the same sum for any thread count
    if (!std::isfinite(FX[p]) || !std::isfinite(FY[p]) || !std::isfinite(FZ[p]))
      throw RunError(who_ + ": non-finite fluid force on particle " + std::to_string(p) + " at step " +
                     std::to_string(s.step) + "; the fluid solution diverged (see its statistics in "
                     "/series/fluid_<id>)");
    total[0] += FX[p], total[1] += FY[p], total[2] += FZ[p];
  }
  return total;
}

double FieldCoupling::drag_time_limit(const Particles& P) const {
  double t = std::numeric_limits<double>::infinity();
  if (coef_.size() != P.size()) return t;
  for (std::size_t p = 0; p < P.size(); ++p)
    if (coef_[p] > 0) t = std::min(t, P.mass[p] / coef_[p]);
  return t;
}

double FieldCoupling::wall_pressure(const Walls& w, std::size_t k, const FluidCells& f) {
  if (!w.cell.present) return 0.0;
  for (int a = 0; a < 3; ++a)
    for (int side = 0; side < 2; ++side)
      if (w.cell.index[a][side] == int(k)) return f.wall_p[a][side];
  return 0.0;
}

double FieldCoupling::mean_fluid_fraction() const {
  if (!mesh_) return 1.0;
  const auto& V = mesh_->volumes();
  double a = 0, v = 0;
  for (std::size_t c = 0; c < V.size(); ++c) a += solid_.af[c] * V[c], v += V[c];
  return a / v;
}

double FieldCoupling::pore_mean_pressure(const FluidCells& f) const {
  if (!mesh_ || f.p.size() != mesh_->cells()) return 0.0;
  const auto& V = mesh_->volumes();
  double pv = 0, v = 0;
  for (std::size_t c = 0; c < V.size(); ++c) {
    const double vf = solid_.af[c] * V[c];
    pv += f.p[c] * vf, v += vf;
  }
  return pv / v;
}

double FieldCoupling::pressure_spread(const FluidCells& f) {
  if (f.p.empty()) return 0.0;
  const auto [lo, hi] = std::minmax_element(f.p.begin(), f.p.end());
  return *hi - *lo;
}

void FieldCoupling::write(Recorder& r, const std::string& group, const FluidCells& f) const {
  if (!mesh_ || f.p.size() != mesh_->cells()) return;
  const mesh::StructuredMesh& m = *mesh_;
  const char* axes[3] = {"nodes_x", "nodes_y", "nodes_z"};
  for (int a = 0; a < 3; ++a) r.array(group + "/" + axes[a], m.nodes(a), {m.nodes(a).size()});
  const std::vector<std::size_t> s{std::size_t(m.n(2)), std::size_t(m.n(1)), std::size_t(m.n(0))};
  const std::vector<std::size_t> s3{s[0], s[1], s[2], 3};
  const std::size_t nc = m.cells();
  auto vec = [&](const std::string& name, auto&& comp) {
    std::vector<double> v(3 * nc);
    for (std::size_t c = 0; c < nc; ++c)
      for (int d = 0; d < 3; ++d) v[3 * c + d] = comp(d, c);
    r.array(group + "/cells/" + name, v, s3);
  };
  r.array(group + "/cells/fluid_fraction", solid_.af, s);
  r.array(group + "/cells/pressure", f.p, s);
  vec("solid_velocity", [&](int d, std::size_t c) { return solid_.vs[d][c]; });
  vec("fluid_velocity", [&](int d, std::size_t c) { return f.u[d][c]; });
  vec("pressure_gradient", [&](int d, std::size_t c) { return f.gradp[d][c]; });
  // R_pf = B u_f - S: the drag force per unit volume on the grains (Eq. 20).
  vec("drag_force_density", [&](int d, std::size_t c) { return solid_.B[c] * f.u[d][c] - solid_.S[d][c]; });
  r.attribute(group, "units", "nodes m; fluid_fraction 1; pressure Pa (excess); solid_velocity, "
                              "fluid_velocity m/s; pressure_gradient Pa/m; drag_force_density N/m^3");
}

json FieldCoupling::save() const {
  json j = json::object();
  if (!mesh_) return j;
  const auto& b = mesh_->box();
  j["box_lo"] = {b.lo[0], b.lo[1], b.lo[2]};
  j["box_hi"] = {b.hi[0], b.hi[1], b.hi[2]};
  j["af"] = binary_array(solid_.af);
  return j;
}

void FieldCoupling::load(const json& j) {
  if (!j.contains("box_lo")) {
    mesh_.reset();
    solid_ = SolidCells{};
    return;
  }
  mesh::Box b;
  for (int a = 0; a < 3; ++a) b.lo[a] = j.at("box_lo").at(a).get<double>(), b.hi[a] = j.at("box_hi").at(a).get<double>();
  mesh_.emplace(n_, b, who_);
  solid_ = SolidCells{};
  solid_.af = array_from_binary(j, "af", who_);
  if (solid_.af.size() != mesh_->cells())
    throw InputError("checkpoint: " + who_ + "/af has " + std::to_string(solid_.af.size()) + " cells, the mesh " +
                     std::to_string(mesh_->cells()) + "; resume with the experiment's own cells");
}

}  // namespace grainlab::fluid
