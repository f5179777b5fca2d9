#pragma once
// What the particles hand a field solver for one coupling interval, and what it hands back,
// per cell of the moving mesh (grainlab::mesh::StructuredMesh, cell c = i + nx (j + ny k)).
// The coupling (field_coupling.hpp) builds SolidCells from the particles and turns
// FluidCells into the grains' loads and the walls' pressures; the solvers
// (fluid/piso_compressible, fluid/cvode_compressible) see only cell arrays and the mesh.
//
// The momentum exchange of Eqs. 20-21, split as CFDEMcoupling does into an implicit and an
// explicit part (docs/fluid-models.md):
//     R_pf(c) = sum over the pieces e of grains in c of k_e (u_f(c) - v_i) / V(c)
//             = B(c) u_f(c) - S(c),
//     k_e = V_e beta_e / a_p(c),   B = sum_e k_e / V,   S = sum_e k_e v_i / V.
// R_pf is the force per unit volume of the fluid on the grains; the fluid feels -R_pf.
#include <array>
#include <cstddef>
#include <vector>

namespace grainlab::fluid {

using CellVector = std::array<std::vector<double>, 3>;

struct SolidCells {
  std::vector<double> af;      // fluid fraction a_f = 1 - a_p, on the mesh now (end of the interval)
  std::vector<double> af_old;  // a_f at the interval's start, on the mesh then (= af at the first coupling)
  CellVector vs;               // cell mean solid velocity (Eq. 21's v_p), m/s
  std::vector<double> B;       // implicit exchange coefficient (kg/m^3/s), >= 0
  CellVector S;                // explicit exchange part (N/m^3)
  std::size_t cells() const { return af.size(); }
};

// The six faces of the mesh box, [axis][side] with side 0 the lower (x_lo...) and 1 the upper.
// sealed: impermeable, moving with the wall (no fluid crosses it); drained: the pressure is
// held at p (a filter stone open to a reservoir).
struct FaceCondition {
  bool drained = false;
  double p = 0;  // Pa, the reservoir's excess pressure (drained only)
};
using BoxConditions = std::array<std::array<FaceCondition, 2>, 3>;

struct FluidCells {
  std::vector<double> p;  // excess pore pressure per cell (Pa): p - p0 of the equation of state
  CellVector u;           // interstitial fluid velocity u_f per cell (m/s)
  CellVector gradp;       // grad p per cell as the solver discretises it (Pa/m)
  // Area-weighted mean pressure on each face of the box, [axis][side] (Pa).
  std::array<std::array<double, 2>, 3> wall_p{};
  void resize(std::size_t n) {
    p.assign(n, 0.0);
    for (int d = 0; d < 3; ++d) u[d].assign(n, 0.0), gradp[d].assign(n, 0.0);
  }
};

}  // namespace grainlab::fluid
