// The SUNDIALS plumbing of DarcyCore (cvode_session.hpp): CVODE BDF with Newton, KLU or
// SPGMR + ILU(0), errors captured (never printed) and turned into RunError.
#include "cvode_session.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunlinsol/sunlinsol_spgmr.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include <algorithm>
#include <cstdlib>

#include "grainlab/fluid/number_text.hpp"
#include "nested_dissection.hpp"
#include "grainlab/errors.hpp"

namespace grainlab::fluid {
namespace {

// SPGMR's Krylov dimension: SUNDIALS' default. A Newton system that needs more is better
// met with a fresh preconditioner (CVODE then refreshes it) than with more Gram-Schmidt
// (16^3, paper regime: 5 costs 22 ms CPU per warm interval, 20 costs 28 ms).
constexpr int kMaxKrylov = 5;

int rhs_cb(realtype t, N_Vector y, N_Vector ydot, void* u) {
  return static_cast<DarcySession*>(u)->system().rhs(t, NV_DATA_S(y), NV_DATA_S(ydot));
}

int jac_cb(realtype t, N_Vector y, N_Vector, SUNMatrix J, void* u, N_Vector, N_Vector, N_Vector) {
  DarcySystem& sys = static_cast<DarcySession*>(u)->system();
  const CsrPattern& p = sys.pattern();
  std::copy(p.row.begin(), p.row.end(), SM_INDEXPTRS_S(J));
  std::copy(p.col.begin(), p.col.end(), SM_INDEXVALS_S(J));
  return sys.jacobian(t, NV_DATA_S(y), SM_DATA_S(J));
}

int psetup_cb(realtype t, N_Vector y, N_Vector, booleantype jok, booleantype* jcur, realtype gamma, void* u) {
  int cur = 0;
  const int r = static_cast<DarcySession*>(u)->precond_setup(t, NV_DATA_S(y), jok, &cur, gamma);
  *jcur = cur ? SUNTRUE : SUNFALSE;
  return r;
}

int psolve_cb(realtype, N_Vector, N_Vector, N_Vector r, N_Vector z, realtype, realtype, int, void* u) {
  static_cast<DarcySession*>(u)->precond_solve(NV_DATA_S(r), NV_DATA_S(z));
  return 0;
}

int jtimes_cb(N_Vector v, N_Vector Jv, realtype, N_Vector, N_Vector, void* u, N_Vector) {
  static_cast<DarcySession*>(u)->jac_times(NV_DATA_S(v), NV_DATA_S(Jv));
  return 0;
}

void error_cb(int, const char* module, const char* function, char* msg, void* u) {
  static_cast<DarcySession*>(u)->error_message(std::string(module) + "/" + function + ": " + msg);
}

// KLU's user ordering (Common.ordering = 3): the grid's nested dissection, whatever the matrix.
SuiteSparse_long nd_order(SuiteSparse_long n, SuiteSparse_long*, SuiteSparse_long*, SuiteSparse_long* perm,
                          klu_l_common* common) {
  const auto& nd = *static_cast<const std::vector<std::int64_t>*>(common->user_data);
  if (SuiteSparse_long(nd.size()) != n) return 0;  // KLU_INVALID
  std::copy(nd.begin(), nd.end(), perm);
  return 1;
}

std::string flag_name(int flag) {
  char* s = CVodeGetReturnFlagName(flag);  // malloc'd by SUNDIALS
  std::string r = s ? s : "flag " + std::to_string(flag);
  std::free(s);
  return r;
}

// What to change, by CVODE's verdict.
std::string fix_for(int flag, const DarcyOptions& o) {
  switch (flag) {
    case CV_TOO_MUCH_WORK:
      return "raise max_steps (now " + std::to_string(o.max_steps) + ") or shorten the coupling interval";
    case CV_TOO_MUCH_ACC:
      return "loosen rtol (now " + number(o.rtol) + ") or atol (now " + number(o.atol) + " Pa)";
    case CV_ERR_FAILURE:
    case CV_CONV_FAILURE:
    case CV_LSETUP_FAIL:
    case CV_LSOLVE_FAIL:
      return "loosen rtol (now " + number(o.rtol) + ") / atol (now " + number(o.atol) +
             " Pa) or shorten the coupling interval; check the solid's a_f and v_s for jumps";
    case CV_FIRST_RHSFUNC_ERR:
    case CV_REPTD_RHSFUNC_ERR:
    case CV_UNREC_RHSFUNC_ERR:
    case CV_RHSFUNC_FAIL:
      return "the pore volume, density or pressure left its range within the interval: shorten "
             "the coupling interval (the solid closes the pores too far in one)";
    default:
      return "check the options (rtol, atol, max_steps, max_order) and the coupling interval";
  }
}

}  // namespace

DarcySession::DarcySession(const mesh::StructuredMesh& m, const DarcyOptions& o) : opt_(o), shape_(m.n()) {
  klu_ = o.linear_solver == "klu";
  sys_.build_pattern(m);
  const auto n = sunindextype(m.cells());
  if (SUNContext_Create(nullptr, &ctx_) != 0) throw RunError(o.who + ": SUNContext_Create failed");
  y_ = N_VNew_Serial(n, ctx_);
  cvode_ = CVodeCreate(CV_BDF, ctx_);
  if (!y_ || !cvode_) throw RunError(o.who + ": could not allocate CVODE for " + std::to_string(n) + " cells");
  CVodeSetErrHandlerFn(cvode_, error_cb, this);  // messages kept for the RunError, not printed
  if (klu_) {
    A_ = SUNSparseMatrix(n, n, sunindextype(sys_.pattern().nnz()), CSR_MAT, ctx_);
    ls_ = SUNLinSol_KLU(y_, A_, ctx_);
    // The grid's nested dissection as KLU's ordering, on the whole matrix (no block
    // triangular form: the stencil of a connected grid is irreducible). SUNDIALS' default
    // COLAMD, and even AMD, fill the 3D stencil several times more.
    if (ls_) {
      nd_ = nested_dissection(m);
      sun_klu_common* common = SUNLinSol_KLUGetCommon(ls_);
      common->btf = 0;
      common->ordering = 3;
      common->user_order = nd_order;
      common->user_data = &nd_;
    }
  } else {
    ls_ = SUNLinSol_SPGMR(y_, SUN_PREC_LEFT, kMaxKrylov, ctx_);
    jac_.assign(sys_.pattern().nnz(), 0.0);
  }
  if (!ls_) throw RunError(o.who + ": could not create the " + o.linear_solver + " linear solver");
}

DarcySession::~DarcySession() {
  CVodeFree(&cvode_);
  if (ls_) SUNLinSolFree(ls_);
  if (A_) SUNMatDestroy(A_);
  if (y_) N_VDestroy(y_);
  if (ctx_) SUNContext_Free(&ctx_);
}

void DarcySession::error_message(const std::string& m) {
  messages_ += (messages_.empty() ? "" : "; ") + m;
  if (messages_.size() > 2000) messages_.erase(0, messages_.size() - 2000);  // the latest matter
}

int DarcySession::precond_setup(double t, const double* y, bool jok, int* jcur, double gamma) {
  *jcur = 0;
  if (!jok) {
    if (sys_.jacobian(t, y, jac_.data()) != 0) return 1;
    *jcur = 1;
    ++jac_evals_;
  }
  return ilu_.factor(sys_.pattern(), jac_, gamma) ? 0 : 1;  // 1: recoverable, CVODE retries
}

void DarcySession::jac_times(const double* v, double* Jv) const {
  const CsrPattern& p = sys_.pattern();
  for (std::size_t r = 0; r < p.n(); ++r) {
    double s = 0;
    for (auto q = p.row[r]; q < p.row[r + 1]; ++q) s += jac_[std::size_t(q)] * v[p.col[std::size_t(q)]];
    Jv[r] = s;
  }
}

void DarcySession::integrate(std::vector<double>& mass, double dt, double h0, DarcyStats& st) {
  auto check = [&](int flag, const char* what) {
    if (flag < 0) throw RunError(opt_.who + ": " + what + " failed: " + flag_name(flag) + " " + messages_);
  };
  messages_.clear();
  jac_evals_ = 0;
  sys_.to_state(mass, NV_DATA_S(y_));
  if (!started_) {
    check(CVodeInit(cvode_, rhs_cb, 0.0, y_), "CVodeInit");
    check(CVodeSetUserData(cvode_, this), "CVodeSetUserData");
    check(CVodeSStolerances(cvode_, opt_.rtol, opt_.atol), "CVodeSStolerances");
    check(CVodeSetMaxOrd(cvode_, opt_.max_order), "CVodeSetMaxOrd");
    check(CVodeSetMaxNumSteps(cvode_, opt_.max_steps), "CVodeSetMaxNumSteps");
    check(CVodeSetLinearSolver(cvode_, ls_, A_), "CVodeSetLinearSolver");
    if (klu_) {
      check(CVodeSetJacFn(cvode_, jac_cb), "CVodeSetJacFn");
    } else {
      check(CVodeSetPreconditioner(cvode_, psetup_cb, psolve_cb), "CVodeSetPreconditioner");
      // J v from the assembled Jacobian instead of a difference quotient (one RHS per Krylov
      // iteration): the same Jacobian, as fresh as KLU's, that the preconditioner factors.
      check(CVodeSetJacTimes(cvode_, nullptr, jtimes_cb), "CVodeSetJacTimes");
      // SUNDIALS' Krylov tolerance (0.05 of Newton's) is kept: its residual is fluid mass
      // lost or gained (a sealed 0.1 % compression drifted by 1.7e-8 of the mass), but 1e-4
      // of it needs more than the 5 Krylov vectors, fails Newton and cut the steps 10x
      // (tests/fluid/test_field_solvers.cpp, SealedCompression...). KLU conserves exactly.
    }
    started_ = true;
  } else {
    check(CVodeReInit(cvode_, 0.0, y_), "CVodeReInit");
  }
  // A fresh KLU factorisation each interval (KLU otherwise reuses the first interval's pivot
  // order): the interval then depends only on the masses and h0, so a resumed run repeats.
  if (klu_) check(SUNLinSol_KLUReInit(ls_, A_, sunindextype(sys_.pattern().nnz()), SUNKLU_REINIT_PARTIAL),
                  "SUNLinSol_KLUReInit");
  check(CVodeSetInitStep(cvode_, std::min(h0, dt)), "CVodeSetInitStep");
  check(CVodeSetStopTime(cvode_, dt), "CVodeSetStopTime");
  // KLU: refactor only when gamma = h l0 has changed by 100 % (CVODE's default 30 %): a
  // 16^3 refactorisation costs ~50 ms and Newton converges as fast on the older factors
  // (5 setups instead of 8 per warm interval, same steps and iterations: 285 vs 420 ms).
  if (klu_) check(CVodeSetDeltaGammaMaxLSetup(cvode_, 1.0), "CVodeSetDeltaGammaMaxLSetup");

  realtype t = 0;
  const int flag = CVode(cvode_, dt, y_, &t, CV_NORMAL);

  long v = 0;
  CVodeGetNumSteps(cvode_, &st.steps);
  CVodeGetLastOrder(cvode_, &st.last_order);
  CVodeGetLastStep(cvode_, &st.last_step);
  CVodeGetCurrentStep(cvode_, &st.next_step);
  CVodeGetNumRhsEvals(cvode_, &st.rhs_evals);
  CVodeGetNumLinSolvSetups(cvode_, &st.lin_setups);
  CVodeGetNumNonlinSolvIters(cvode_, &st.nonlin_iters);
  CVodeGetNumNonlinSolvConvFails(cvode_, &st.nonlin_conv_fails);
  CVodeGetNumErrTestFails(cvode_, &st.err_test_fails);
  if (klu_) {
    CVodeGetNumJacEvals(cvode_, &v);
    st.jac_evals = v;
    st.lin_iters = st.prec_evals = st.prec_solves = 0;
  } else {
    st.jac_evals = jac_evals_;
    CVodeGetNumLinIters(cvode_, &st.lin_iters);
    CVodeGetNumPrecEvals(cvode_, &st.prec_evals);
    CVodeGetNumPrecSolves(cvode_, &st.prec_solves);
  }
  if (flag < 0) {
    realtype tc = t;
    CVodeGetCurrentTime(cvode_, &tc);
    std::string m = opt_.who + ": CVODE failed with " + flag_name(flag) + " at t = " + number(tc) +
                    " s into the coupling interval of " + number(dt) + " s (" + std::to_string(st.steps) +
                    " steps, last step " + number(st.last_step) + " s)";
    if (!sys_.problem().empty()) m += "; last rejected state: " + sys_.problem();
    if (!messages_.empty()) m += "; CVODE said: " + messages_;
    throw RunError(m + ". Fix: " + fix_for(flag, opt_));
  }
  sys_.to_mass(NV_DATA_S(y_), mass);
}

}  // namespace grainlab::fluid
