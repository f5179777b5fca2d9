#pragma once
// The particle side of a field solver's coupling (docs/fluid-models.md "Field solvers"):
// at every coupling the mesh follows the walls (Eq. 19), the exact particle-cell table is
// rebuilt, and the grains become the cell arrays a solver needs (field_cells.hpp: a_f now
// and at the last coupling, the mean solid velocity, the drag split B u - S of Eqs. 20-21);
// after the solve, the solver's cells become the grains' loads (drag per piece and the
// pressure-gradient force, Eqs. 21-23) and the walls' pore pressures. One implementation
// for fluid/piso_compressible and fluid/cvode_compressible, so swapping one for the other
// changes the fluid and nothing else.
//
// Per piece e of grain i in cell c (the table's entries, volume V_e):
//   k_e = V_e beta_e / a_p(c),  beta_e = drag law at (a_f(c), d_i, |u_f(c) - v_i|)
//   drag          f_d,e = k_e (u_f(c) - v_i)                          (Eq. 21)
//   gradient      f_p,e = -V_e grad p(c)                              (Eq. 23)
// u_f in the slip is the fluid's velocity of the last coupling (the nonlinear part of beta
// lags one coupling; the linear part B is implicit in the solvers).
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "grainlab/component.hpp"
#include "grainlab/fluid/field_cells.hpp"
#include "grainlab/mesh/particle_cells.hpp"
#include "grainlab/mesh/structured_mesh.hpp"

namespace grainlab::fluid {

class FieldCoupling {
 public:
  FieldCoupling(const mesh::Index3& n, std::string who) : n_(n), who_(std::move(who)) {}

  // The mesh follows the walls and the table, a_f (checked in (0, 1]) and the solid
  // velocity are rebuilt; a_f of the previous coupling becomes af_old. Then the drag law
  // gives B and S at the slip against `u_f` (the fluid's last velocity; nullptr: at rest
  // relative to the grains' cell mean, for the first coupling).
  const SolidCells& gather(SimState& s, const DragLaw& drag, double rho_f, double mu_f,
                           const CellVector* u_f);
  // Sets the grains' external forces from the solved cells: drag per piece (with the
  // k_e of gather) and, when `gradp_force`, the pressure-gradient force. Returns the
  // fluid's total force on the grains (N).
  std::array<double, 3> apply(SimState& s, const FluidCells& f, bool gradp_force);

  bool ready() const { return mesh_.has_value(); }
  const mesh::StructuredMesh& mesh() const { return *mesh_; }
  const SolidCells& solid() const { return solid_; }
  // The smallest m_i / sum_e k_e over the grains: the drag's relaxation time, whose
  // explicit hold over a coupling interval T is stable below 2 m / c (the limit reported
  // is m / c, half of that); +inf before the first coupling.
  double drag_time_limit(const Particles& P) const;
  // Pore pressure on wall k of the scene's list from the solver's box faces (0 for a wall
  // that is not one of the cell's six).
  static double wall_pressure(const Walls& w, std::size_t k, const FluidCells& f);
  // Volume means over the cells: a_f, and p weighted by the pore volume (the pore
  // pressure a lumped model would report), and max - min of p.
  double mean_fluid_fraction() const;
  double pore_mean_pressure(const FluidCells& f) const;
  static double pressure_spread(const FluidCells& f);

  // nodes_x/y/z and cells/{fluid_fraction, solid_velocity, fluid_velocity, pressure,
  // pressure_gradient, drag_force_density} under `group` (docs/results.md).
  void write(Recorder& r, const std::string& group, const FluidCells& f) const;

  // What a resumed run needs to continue bit for bit: the mesh's box and the a_f and
  // table-independent arrays of the last coupling (the table itself is rebuilt).
  json save() const;
  void load(const json& j);

 private:
  mesh::Index3 n_;
  std::string who_;
  std::optional<mesh::StructuredMesh> mesh_;
  mesh::ParticleCells table_;
  SolidCells solid_;
  std::vector<double> ap_, e_af_, e_d_, e_slip_, e_beta_, e_k_, coef_;
};

}  // namespace grainlab::fluid
