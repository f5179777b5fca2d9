#pragma once
// The SUNDIALS objects of one DarcyCore: context, state vector, CVODE (BDF, Newton) and the
// linear solver (KLU on the analytic sparse Jacobian, or SPGMR with ILU(0)), created at the
// first interval and re-initialised at every one after (CVodeReInit).
#include <memory>
#include <string>
#include <vector>

#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>
#include <sundials/sundials_nvector.h>

#include "darcy_core.hpp"
#include "darcy_system.hpp"
#include "ilu0.hpp"

namespace grainlab::fluid {

class DarcySession {
 public:
  DarcySession(const mesh::StructuredMesh& m, const DarcyOptions& o);
  ~DarcySession();
  DarcySession(const DarcySession&) = delete;
  DarcySession& operator=(const DarcySession&) = delete;

  DarcySystem& system() { return sys_; }
  const mesh::Index3& shape() const { return shape_; }  // the mesh the pattern was built for
  // Integrates the masses over [0, dt] (set_interval done), starting with step h0 (0: CVODE
  // chooses). Throws RunError naming the CVODE flag when CVODE gives up.
  void integrate(std::vector<double>& mass, double dt, double h0, DarcyStats& st);

  // Callbacks (C linkage trampolines in cvode_session.cpp).
  int precond_setup(double t, const double* y, bool jok, int* jcur, double gamma);
  void jac_times(const double* v, double* Jv) const;
  void precond_solve(const double* r, double* z) const { ilu_.solve(r, z); }
  void error_message(const std::string& m);

 private:
  DarcyOptions opt_;  // a copy: the owning DarcyCore may move
  mesh::Index3 shape_;
  DarcySystem sys_;
  Ilu0 ilu_;
  std::vector<std::int64_t> nd_;  // klu: the fill-reducing order (nested_dissection.hpp)
  std::vector<double> jac_;  // SPGMR: the Jacobian the preconditioner was last built from
  std::string messages_;     // CVODE's messages in this interval (never printed)
  bool klu_ = true, started_ = false;
  long jac_evals_ = 0;        // SPGMR: Jacobians the preconditioner computed this interval
  SUNContext ctx_ = nullptr;
  N_Vector y_ = nullptr;
  SUNMatrix A_ = nullptr;  // klu only
  SUNLinearSolver ls_ = nullptr;
  void* cvode_ = nullptr;
};

}  // namespace grainlab::fluid
