#pragma once
// The numerical core of fluid/piso_compressible: the compressible volume-averaged
// Navier-Stokes equations of unresolved CFD-DEM (the paper's Eqs. 16-18) on the structured
// mesh that follows the walls (Eq. 19), by PISO as CFDEMcoupling's cfdemSolverPiso family
// does. Cell arrays in, cell arrays out (field_cells.hpp); no particles (docs/fluid-piso.md).
//
// Discretisation (first-order implicit Euler in time, collocated cell-centred finite volumes):
//  - Unknowns per cell: the excess pressure p and the interstitial velocity u; the density
//    from Eq. 18, rho = rho0 + C_f p. The cell's fluid mass m = rho a_f V, with a_f V from
//    s.af * V_new now and s.af_old * V_old before, so the ALE mass balance of Eq. 16
//        (m_new - m_old) / dt + sum_f phi_f = 0
//    holds per cell to the pressure solver's tolerance and in total to round-off.
//  - Face mass flux relative to the mesh (outward), with the mesh's swept volumes as the
//    space conservation law (never V_new - V_old recomputed another way):
//        phi_f = rho_f a_f,f (u_f . A - swept_f / dt)
//    A the face's area averaged over the move (the area the swept volume integrates), so a
//    fluid moving with the mesh crosses no face; the cell sizes of the last step's end are
//    kept for it, and advance checks that the mesh moved once since.
//    rho_f = mean of the two cells' densities, lagged one corrector; a_f,f = mean of the two
//    cells' new a_f. u_f by momentum (Rhie-Chow-type) interpolation: HbyA interpolated to the
//    face plus the compact face pressure gradient, u_f . A = HbyA_f . A - D_f A dp/dn with
//    D = a_f V / a_P, so the pressure does not checkerboard.
//  - Momentum (Eq. 17), implicit predictor, one matrix for the three components:
//        a_P = rho_old a_f V_new / dt + B V + sum_out phi_f (upwind) + viscous,
//    first-order upwind convection with the previous step's relative flux phi (lagged), the
//    viscous term div(a_f mu grad u) implicit (the transpose part of T and the bulk
//    viscosity neglected), the implicit drag B u (stiff drag never limits the step), the
//    explicit part S of R_pf and the pressure term -a_f V grad p explicit (Gauss gradient).
//  - Pressure: Eq. 16 with Eq. 18 implicit in p, psi = C_f:
//        C_f a_f V_new p / dt + sum_f rho_f a_f,f D_f A (p_P - p_N) / d
//            = (m_old - rho0 a_f V_new) / dt - sum_f rho_f a_f,f (HbyA_f . A - swept_f / dt),
//    symmetric positive definite (the face density lagged), solved by Eigen's
//    ConjugateGradient with a diagonal preconditioner; `correctors` PISO corrections, each
//    followed by the flux and the explicit velocity correction u = HbyA - D grad p.
//  - Walls. Sealed: impermeable and moving with the mesh (phi = 0 relative to the mesh),
//    no-slip at the wall's velocity (normal component swept / (A dt)), zero normal pressure
//    gradient. Drained: p = FaceCondition::p on the face, zero-gradient velocity, the flux
//    from HbyA of the boundary cell and the half-cell pressure gradient, the face density
//    rho0 + C_f p_face.
//  - Output: p, u, the Gauss gradient of p (face pressures as above: the mean of the two
//    cells, the cell's own at a sealed face, the held value at a drained one) and
//    wall_p = each box face's area-weighted mean pressure, extrapolated from the boundary
//    cells with their gradient (sealed) or the held value (drained).
// Failure is never hidden: every limit, solver failure, non-physical value or NaN throws
// RunError naming `who`, the limit, the value and the fix.
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "grainlab/fluid/field_cells.hpp"
#include "grainlab/mesh/structured_mesh.hpp"
#include "grainlab/params.hpp"

namespace grainlab::fluid {

struct PisoOptions {
  double rho0 = 1000;   // kg/m^3 at p = 0 (Eq. 18)
  double C_f = 4.4e-7;  // s^2/m^2, d rho = C_f dp (Eq. 18); c = 1 / sqrt(C_f)
  double mu = 1.5e-3;   // Pa s
  int correctors = 2;   // PISO pressure corrections per step (>= 1; 2 is PISO proper)
  double pressure_tolerance = 1e-10;  // relative residual |b - A p| / |b|
  double momentum_tolerance = 1e-10;  // the same for each velocity component
  int max_iterations = 2000;          // per linear solve
  double max_courant = 1.0;           // convective: dt <= max_courant h / |u|
  double max_acoustic_courant = 2.0;  // dt <= max_acoustic_courant h / c
  bool convection = true, viscous = true;
  BoxConditions faces;  // sealed unless drained
  std::string who = "fluid";  // JSON pointer of the component: prefixes every error
};

struct PisoStats {
  int momentum_iterations = 0;     // the predictor's, most over the three components
  double momentum_residual = 0;    // its largest final relative residual
  std::vector<int> pressure_iterations;   // per corrector
  std::vector<double> pressure_residual;  // per corrector, final relative residual
  double continuity_error = 0;  // sum_c |m_new - m_old + dt sum_f phi_f| / sum_c m_new
  double courant = 0;           // dt max_c sum_a |u_a| / h_a, with the step's final u
  double acoustic_courant = 0;  // dt c / h
  double fluid_mass = 0;        // sum_c rho a_f V after the step (kg)
};

class PisoCore {
 public:
  explicit PisoCore(PisoOptions o);  // InputError naming o.who for an option out of range
  ~PisoCore();
  PisoCore(PisoCore&&) noexcept;
  PisoCore& operator=(PisoCore&&) noexcept;

  // u = 0, p = p_initial everywhere (rho from Eq. 18); checks s against m.
  void initialise(const mesh::StructuredMesh& m, const SolidCells& s, double p_initial);
  // The same with a pressure per cell (an initial pulse or profile).
  void initialise(const mesh::StructuredMesh& m, const SolidCells& s, const std::vector<double>& p_initial);
  // One step over [t, t + dt]. m has already moved to the interval's end (its swept volumes
  // and old_volumes describe this interval; 0 swept at the first call); s.af_old is on the
  // old mesh, s.af on the new. Throws RunError (see the top of this file).
  void advance(const mesh::StructuredMesh& m, const SolidCells& s, double dt, FluidCells& out);
  // The smaller of max_courant h / |u| and max_acoustic_courant h / c over the cells, with
  // the current u; +inf when nothing limits (no axis with two cells or a drained face).
  double max_time_step(const mesh::StructuredMesh& m) const;

  const PisoStats& stats() const;
  double fluid_mass() const;  // sum_c rho a_f V on the last mesh and a_f seen
  const std::vector<double>& pressure() const;
  const CellVector& velocity() const;
  const PisoOptions& options() const;

  // The state (p, u, the face fluxes) as binary doubles: load + advance is bit-identical to
  // never having saved.
  json save() const;
  void load(const json& j);

 private:
  struct Impl;
  std::unique_ptr<Impl> d_;
};

}  // namespace grainlab::fluid
