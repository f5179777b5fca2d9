#pragma once
// The Darcy-limit pore-pressure equation on a deforming granular skeleton (Goren et al.
// 2010, JGR 115 B09216), integrated in time by SUNDIALS CVODE; the numerical core of
// fluid/cvode_compressible (docs/fluid-darcy.md). The particle coupling is not here: it
// builds SolidCells, moves the mesh and calls advance() once per coupling interval.
//
// Formulation. State: the fluid mass m_c of every cell (kg), so that mass is conserved
// exactly and the sealed limit is exact. Over an interval of length dt (local time t in
// [0, dt]) each cell's pore volume varies linearly,
//     V_f,c(t) = af_old V_old + (af V_new - af_old V_old) t / dt,
// and the pressure follows from the linear equation of state (the paper's Eq. 18):
//     rho_c = m_c / V_f,c,   p_c = (rho_c - rho0) / C_f     (p: excess pressure).
// Mass balance of a cell of the moving mesh:
//     dm_c/dt = - sum over c's faces of F_f,
//     F_f = rho_f [ q_f . A + a_f,f ( (v_s . A)_f - swept_f / dt ) ],
//     q = -(k / mu) grad p (Darcy, relative to the solid),   k = mu a_f^2 / B,
// k per cell from the drag law's implicit coefficient B (steady Darcy flow:
// a_f grad p = -B (u - v_s)), harmonic mean at faces, two-point gradient; rho_f, a_f,f and
// (v_s . A)_f arithmetic means of the two cells. The second term is the pore fluid the
// solid carries across the moving face. Sealed box faces: F = 0. Drained box faces: p held
// at FaceCondition::p, Darcy flux over the half cell (distance h/2), no solid-carried term.
// Linear limit: n beta_f Dp/Dt = div((k/mu) grad p) - div(v_s) (Goren et al. 2010; the
// mesh velocity drops out, docs/fluid-darcy.md).
//
// What CVODE integrates: the mass scaled to a pressure, y_c = (m_c - rho0 V_f,c(t)) /
// (C_f V_f,c(dt)), so that y_c(dt) = p_c at the interval's end; an affine map of m_c, so the
// discrete mass balance is integrated unchanged, rtol is relative to the pressure and atol
// is in Pa.
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "grainlab/fluid/field_cells.hpp"
#include "grainlab/mesh/structured_mesh.hpp"
#include "grainlab/params.hpp"

namespace grainlab::fluid {

struct DarcyOptions {
  double rho0 = 1000;     // reference density of the equation of state (kg/m^3)
  double C_f = 4.4e-7;    // fluid compressibility (1/Pa), K_f = rho0 / C_f
  double mu = 1.5e-3;     // dynamic viscosity (Pa s)
  std::string linear_solver = "klu";  // "klu" (sparse direct) or "spgmr" (ILU(0)-preconditioned)
  double rtol = 1e-6;     // relative to the pressure
  double atol = 1e-3;     // Pa (the state is scaled to a pressure, see above)
  long max_steps = 100000;  // CVODE steps per coupling interval
  int max_order = 5;      // BDF order limit
  BoxConditions faces;    // sealed (default) or drained, per box face
  std::string who = "fluid";  // the component's JSON pointer, first word of every error
};

// CVODE's counters for the last advance() (each interval re-initialises CVODE).
struct DarcyStats {
  long steps = 0, rhs_evals = 0, jac_evals = 0, lin_setups = 0;
  long nonlin_iters = 0, nonlin_conv_fails = 0, err_test_fails = 0;
  long lin_iters = 0, prec_evals = 0, prec_solves = 0;  // spgmr only
  int last_order = 0;
  double last_step = 0;   // the last step CVODE took (s)
  double next_step = 0;   // the step it would take next: the next interval's initial step
  double seconds = 0;     // wall time of the advance
};

class DarcySession;  // the SUNDIALS objects (cvode_session.cpp)

class DarcyCore {
 public:
  explicit DarcyCore(DarcyOptions o);
  ~DarcyCore();
  DarcyCore(DarcyCore&&) noexcept;
  DarcyCore& operator=(DarcyCore&&) noexcept;

  // Masses from p_initial and s.af on the mesh as it is now.
  void initialise(const mesh::StructuredMesh& m, const SolidCells& s, double p_initial);
  // One coupling interval: m has already been moved to the interval's end (its swept
  // volumes and old_volumes() describe this interval; none before the first move).
  void advance(const mesh::StructuredMesh& m, const SolidCells& s, double dt, FluidCells& out);

  const DarcyStats& stats() const { return stats_; }
  double fluid_mass() const;  // sum of the cell masses (kg)
  const std::vector<double>& masses() const { return mass_; }
  const DarcyOptions& options() const { return opt_; }
  // The explicit (forward Euler) diffusion limit, min over cells of 1 / (2 c_v sum_a 1/h_a^2)
  // over the axes with more than one cell, c_v = k K_f / (mu a_f): what an explicit scheme
  // could step; for reporting how far CVODE steps beyond it.
  double explicit_limit(const mesh::StructuredMesh& m, const SolidCells& s) const;

  // The masses and the next initial step: a resumed run repeats the uninterrupted one bit
  // for bit. Vectors as json::binary of the doubles' bytes.
  json save() const;
  void load(const json& j);

 private:
  DarcyOptions opt_;
  std::vector<double> mass_;
  double h_next_ = 0;  // 0: let CVODE choose the first interval's initial step
  DarcyStats stats_;
  std::unique_ptr<DarcySession> session_;
};

}  // namespace grainlab::fluid
