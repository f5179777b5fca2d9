// PISO for the compressible volume-averaged equations on the moving structured mesh
// (piso_core.hpp has the discretisation; docs/fluid-piso.md the reasoning and the tests).
#include "piso_core.hpp"

#include "grainlab/fluid/number_text.hpp"

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCore>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "grainlab/errors.hpp"

namespace grainlab::fluid {

namespace {

using SpMat = Eigen::SparseMatrix<double>;  // column-major: serial products, thread-independent
using Vec = Eigen::VectorXd;

bool finite(double v) { return std::isfinite(v); }

}  // namespace

struct PisoCore::Impl {
  PisoOptions o;
  PisoStats stats;
  bool ready = false;
  // State: all a load + advance needs to repeat an uninterrupted run bit for bit.
  std::vector<double> p;
  CellVector u;
  std::array<std::vector<double>, 3> phi;  // face mass flux relative to the mesh, towards +axis
  std::array<double, 3> h_prev{};  // cell sizes on the mesh of the last step's end
  double mass = 0;

  // Connectivity and matrix patterns, built for one mesh size and reused every step.
  mesh::Index3 n{0, 0, 0};
  std::size_t nc = 0;
  struct Face {
    std::int64_t lo, hi;  // the cells below and above (-1 beyond the box)
    std::size_t f;        // index among the axis' faces
    int side;             // boundary: 0 lower, 1 upper; interior: -1
  };
  std::array<std::vector<Face>, 3> faces;
  SpMat M, P;  // momentum and pressure matrices, same 7-point pattern
  std::vector<std::size_t> diag_at;  // value index of (c, c)
  // Per interior face, value indices of (lo,lo) (lo,hi) (hi,lo) (hi,hi), per axis.
  std::array<std::vector<std::array<std::size_t, 4>>, 3> pair_at;

  // Workspace.
  std::vector<double> rho, afv, m_old, excess, aP, D;
  CellVector b0, hbya, grad;
  Vec rhs, x, tmp;

  std::string err(const std::string& m) const { return o.who + ": " + m; }
  void build(const mesh::StructuredMesh& m);
  void check_inputs(const mesh::StructuredMesh& m, const SolidCells& s) const;
  void gauss_grad(const mesh::StructuredMesh& m, const std::vector<double>& q, CellVector& g) const;
  struct Limits {
    double convective, acoustic, h, rate;
  };
  Limits limits(const mesh::StructuredMesh& m) const;
  bool axis_active(const mesh::StructuredMesh& m, int a) const {
    return m.n(a) > 1 || o.faces[a][0].drained || o.faces[a][1].drained;
  }
  void check_state(const char* when) const;
  void step(const mesh::StructuredMesh& m, const SolidCells& s, double dt, FluidCells& out);
  std::vector<double> keep_p;  // the state before the step, restored if it fails
  CellVector keep_u;
  std::array<std::vector<double>, 3> keep_phi;
};

void PisoCore::Impl::build(const mesh::StructuredMesh& m) {
  n = m.n();
  nc = m.cells();
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(7 * nc);
  for (std::size_t c = 0; c < nc; ++c) t.emplace_back(int(c), int(c), 0.0);
  for (int a = 0; a < 3; ++a) {
    faces[a].clear();
    mesh::Index3 fm = n;
    fm[a] += 1;
    for (int k = 0; k < fm[2]; ++k)
      for (int j = 0; j < fm[1]; ++j)
        for (int i = 0; i < fm[0]; ++i) {
          mesh::Index3 ijk{i, j, k};
          const int ia = ijk[a];
          Face F{-1, -1, m.face_index(a, i, j, k), -1};
          if (ia > 0) {
            mesh::Index3 q = ijk;
            q[a] -= 1;
            F.lo = std::int64_t(m.index(q[0], q[1], q[2]));
          }
          if (ia < n[a]) F.hi = std::int64_t(m.index(i, j, k));
          if (F.lo < 0) F.side = 0;
          if (F.hi < 0) F.side = 1;
          if (F.lo >= 0 && F.hi >= 0) {
            t.emplace_back(int(F.lo), int(F.hi), 0.0);
            t.emplace_back(int(F.hi), int(F.lo), 0.0);
          }
          faces[a].push_back(F);
        }
  }
  M.resize(int(nc), int(nc));
  M.setFromTriplets(t.begin(), t.end());
  M.makeCompressed();
  P = M;
  const double* base = M.valuePtr();
  diag_at.resize(nc);
  for (std::size_t c = 0; c < nc; ++c) diag_at[c] = std::size_t(&M.coeffRef(int(c), int(c)) - base);
  for (int a = 0; a < 3; ++a) {
    pair_at[a].clear();
    for (const Face& F : faces[a])
      if (F.side < 0) {
        const int l = int(F.lo), h = int(F.hi);
        pair_at[a].push_back({std::size_t(&M.coeffRef(l, l) - base), std::size_t(&M.coeffRef(l, h) - base),
                              std::size_t(&M.coeffRef(h, l) - base), std::size_t(&M.coeffRef(h, h) - base)});
      }
  }
  for (auto* v : {&rho, &afv, &m_old, &excess, &aP, &D}) v->assign(nc, 0.0);
  for (int d = 0; d < 3; ++d) b0[d].assign(nc, 0.0), hbya[d].assign(nc, 0.0), grad[d].assign(nc, 0.0);
  rhs.resize(Eigen::Index(nc));
  x.resize(Eigen::Index(nc));
  tmp.resize(Eigen::Index(nc));
}

void PisoCore::Impl::check_inputs(const mesh::StructuredMesh& m, const SolidCells& s) const {
  const std::size_t N = m.cells();
  auto size = [&](std::size_t got, const char* what) {
    if (got != N)
      throw RunError(err(std::string("the solid cells' ") + what + " has " + std::to_string(got) +
                         " values for a mesh of " + std::to_string(N) +
                         " cells; build SolidCells on the fluid's mesh"));
  };
  size(s.af.size(), "af");
  size(s.af_old.size(), "af_old");
  size(s.B.size(), "B");
  for (int d = 0; d < 3; ++d) {
    size(s.S[d].size(), "S");
    if (!s.vs[d].empty()) size(s.vs[d].size(), "vs");
  }
  for (std::size_t c = 0; c < N; ++c) {
    for (const double* a : {&s.af[c], &s.af_old[c]})
      if (!(*a > 0 && *a <= 1))
        throw RunError(err("fluid fraction a_f = " + number(*a) + " in cell " + std::to_string(c) +
                           (a == &s.af[c] ? "" : " (af_old)") +
                           " is outside (0, 1]; the solid volume exceeds the cell (refine the "
                           "void-fraction model or coarsen the mesh) or the input is corrupt"));
    if (!(finite(s.B[c]) && s.B[c] >= 0))
      throw RunError(err("the implicit exchange coefficient B = " + number(s.B[c]) + " kg/m^3/s in cell " +
                         std::to_string(c) + " is not finite and >= 0; check the drag law's inputs"));
    for (int d = 0; d < 3; ++d) {
      if (!finite(s.S[d][c]))
        throw RunError(err("the explicit exchange S_" + std::string(1, "xyz"[d]) + " = " + number(s.S[d][c]) +
                           " N/m^3 in cell " + std::to_string(c) +
                           " is not finite; a particle velocity or drag coefficient is NaN/inf upstream"));
      if (!s.vs[d].empty() && !finite(s.vs[d][c]))
        throw RunError(err("the solid velocity vs_" + std::string(1, "xyz"[d]) + " = " + number(s.vs[d][c]) +
                           " m/s in cell " + std::to_string(c) + " is not finite"));
    }
  }
}

void PisoCore::Impl::check_state(const char* when) const {
  for (std::size_t c = 0; c < nc; ++c) {
    const double r = o.rho0 + o.C_f * p[c];
    if (!finite(p[c]) || !finite(u[0][c]) || !finite(u[1][c]) || !finite(u[2][c]))
      throw RunError(err(std::string("NaN/inf ") + when + " in cell " + std::to_string(c) + " (p = " +
                         number(p[c]) + " Pa, u = (" + number(u[0][c]) + ", " + number(u[1][c]) + ", " +
                         number(u[2][c]) + ") m/s); reduce the time step or check the inputs"));
    if (!(r > 0))
      throw RunError(err(std::string("the fluid density ") + when + " is " + number(r) + " kg/m^3 in cell " +
                         std::to_string(c) + " (p = " + number(p[c]) + " Pa, rho = rho0 + C_f p, Eq. 18); "
                         "the pore fluid has been stretched beyond cavitation: reduce the time step "
                         "or the loading rate"));
  }
}

// Gauss gradient: face pressure = mean of the two cells, the cell's own at a sealed face
// (zero normal gradient), the held value at a drained face. The mesh is uniform per axis.
void PisoCore::Impl::gauss_grad(const mesh::StructuredMesh& m, const std::vector<double>& q,
                                CellVector& g) const {
  for (int a = 0; a < 3; ++a) {
    const double h = (m.box().hi[a] - m.box().lo[a]) / n[a];
    std::fill(g[a].begin(), g[a].end(), 0.0);
    for (const Face& F : faces[a]) {
      double pf;
      if (F.side < 0)
        pf = 0.5 * (q[F.lo] + q[F.hi]);
      else {
        const std::size_t c = std::size_t(F.side == 0 ? F.hi : F.lo);
        pf = o.faces[a][F.side].drained ? o.faces[a][F.side].p : q[c];
      }
      if (F.lo >= 0) g[a][F.lo] += pf / h;
      if (F.hi >= 0) g[a][F.hi] -= pf / h;
    }
  }
}

PisoCore::Impl::Limits PisoCore::Impl::limits(const mesh::StructuredMesh& m) const {
  const double inf = std::numeric_limits<double>::infinity();
  Limits L{inf, inf, inf, 0};
  double hs[3];
  for (int a = 0; a < 3; ++a) {
    hs[a] = (m.box().hi[a] - m.box().lo[a]) / m.n(a);
    if (axis_active(m, a)) L.h = std::min(L.h, hs[a]);
  }
  if (L.h == inf) return L;
  L.acoustic = o.max_acoustic_courant * L.h * std::sqrt(o.C_f);
  if (ready && u[0].size() == m.cells())
    for (std::size_t c = 0; c < m.cells(); ++c) {
      double r = 0;
      for (int a = 0; a < 3; ++a)
        if (axis_active(m, a)) r += std::abs(u[a][c]) / hs[a];
      L.rate = std::max(L.rate, r);
    }
  if (L.rate > 0) L.convective = o.max_courant / L.rate;
  return L;
}

PisoCore::PisoCore(PisoOptions o) : d_(std::make_unique<Impl>()) {
  d_->o = std::move(o);
  const PisoOptions& q = d_->o;
  auto bad = [&](bool b, const std::string& what) {
    if (b) throw InputError(q.who + ": " + what);
  };
  bad(!(q.rho0 > 0 && finite(q.rho0)), "rho0 = " + number(q.rho0) + " kg/m^3; give a positive density");
  bad(!(q.C_f > 0 && finite(q.C_f)), "C_f = " + number(q.C_f) + " s^2/m^2; give a positive compressibility (water: 4.4e-7)");
  bad(!(q.mu >= 0 && finite(q.mu)), "mu = " + number(q.mu) + " Pa s; give a viscosity >= 0");
  bad(q.correctors < 1, "correctors = " + std::to_string(q.correctors) + "; PISO needs at least 1 (2 usual)");
  bad(!(q.pressure_tolerance > 0 && q.momentum_tolerance > 0), "the solver tolerances must be > 0");
  bad(q.max_iterations < 1, "max_iterations must be >= 1");
  bad(!(q.max_courant > 0 && q.max_acoustic_courant > 0), "max_courant and max_acoustic_courant must be > 0");
}
PisoCore::~PisoCore() = default;
PisoCore::PisoCore(PisoCore&&) noexcept = default;
PisoCore& PisoCore::operator=(PisoCore&&) noexcept = default;

const PisoStats& PisoCore::stats() const { return d_->stats; }
double PisoCore::fluid_mass() const { return d_->mass; }
const std::vector<double>& PisoCore::pressure() const { return d_->p; }
const CellVector& PisoCore::velocity() const { return d_->u; }
const PisoOptions& PisoCore::options() const { return d_->o; }

double PisoCore::max_time_step(const mesh::StructuredMesh& m) const {
  const auto L = d_->limits(m);
  return std::min(L.convective, L.acoustic);
}

void PisoCore::initialise(const mesh::StructuredMesh& m, const SolidCells& s, double p_initial) {
  initialise(m, s, std::vector<double>(m.cells(), p_initial));
}

void PisoCore::initialise(const mesh::StructuredMesh& m, const SolidCells& s,
                          const std::vector<double>& p_initial) {
  Impl& I = *d_;
  I.check_inputs(m, s);
  if (p_initial.size() != m.cells())
    throw RunError(I.err("the initial pressure has " + std::to_string(p_initial.size()) +
                         " values for a mesh of " + std::to_string(m.cells()) + " cells"));
  I.build(m);
  for (int a = 0; a < 3; ++a) I.h_prev[a] = (m.box().hi[a] - m.box().lo[a]) / m.n(a);
  I.p = p_initial;
  for (int d = 0; d < 3; ++d) I.u[d].assign(I.nc, 0.0);
  for (int a = 0; a < 3; ++a) I.phi[a].assign(m.faces(a), 0.0);
  I.check_state("at the start");
  I.mass = 0;
  for (std::size_t c = 0; c < I.nc; ++c) I.mass += (I.o.rho0 + I.o.C_f * I.p[c]) * s.af[c] * m.volumes()[c];
  I.ready = true;
  I.stats = PisoStats{};
  I.stats.fluid_mass = I.mass;
}

void PisoCore::advance(const mesh::StructuredMesh& m, const SolidCells& s, double dt, FluidCells& out) {
  Impl& I = *d_;
  const PisoOptions& o = I.o;
  if (!I.ready) throw RunError(I.err("advance before initialise (or load); initialise the fluid first"));
  if (m.cells() != I.p.size() || m.faces(0) != I.phi[0].size() || m.faces(1) != I.phi[1].size() ||
      m.faces(2) != I.phi[2].size())
    throw RunError(I.err("the mesh has " + std::to_string(m.cells()) + " cells, the fluid state " +
                         std::to_string(I.p.size()) + "; the mesh must keep its cell counts"));
  if (I.nc != m.cells() || I.n != m.n()) I.build(m);  // after load
  if (!(dt > 0 && finite(dt))) throw RunError(I.err("time step dt = " + number(dt) + " s; it must be > 0"));
  I.check_inputs(m, s);
  {  // the swept volumes must describe one move from the mesh the fluid last saw
    const double v = I.h_prev[0] * I.h_prev[1] * I.h_prev[2], v_old = m.old_volumes()[0];
    if (!(std::abs(v_old - v) <= 1e-9 * v))
      throw RunError(I.err("the mesh's old cell volume " + number(v_old) + " m^3 is not that of the mesh at the "
                           "last step's end (" + number(v) + " m^3); move the mesh exactly once per advance"));
  }
  {
    const auto L = I.limits(m);
    const double tol = 1 + 1e-12;  // dt computed as the limit itself passes
    if (dt > L.acoustic * tol)
      throw RunError(I.err("dt = " + number(dt) + " s exceeds the acoustic limit max_acoustic_courant h / c = " +
                           number(o.max_acoustic_courant) + " x " + number(L.h) + " m / " + number(1 / std::sqrt(o.C_f)) +
                           " m/s = " + number(L.acoustic) + " s (acoustic Courant " +
                           number(dt / (L.h * std::sqrt(o.C_f))) + "); couple more often (every: {steps: N} with N " +
                           number(std::ceil(dt / L.acoustic)) + " times smaller) or raise max_acoustic_courant"));
    if (dt > L.convective * tol)
      throw RunError(I.err("dt = " + number(dt) + " s exceeds the convective Courant limit max_courant / max(sum |u|/h) = " +
                           number(o.max_courant) + " / " + number(L.rate) + " 1/s = " + number(L.convective) +
                           " s; couple more often (every: {steps: N} with N " + number(std::ceil(dt / L.convective)) +
                           " times smaller) or raise max_courant"));
  }
  // A failed step leaves the state as it was (the caller may reload or stop).
  I.keep_p = I.p;
  I.keep_u = I.u;
  I.keep_phi = I.phi;
  try {
    I.step(m, s, dt, out);
  } catch (...) {
    I.p.swap(I.keep_p);
    I.u.swap(I.keep_u);
    I.phi.swap(I.keep_phi);
    throw;
  }
}

void PisoCore::Impl::step(const mesh::StructuredMesh& m, const SolidCells& s, double dt, FluidCells& out) {
  Impl& I = *this;
  const PisoOptions& o = I.o;
  const std::size_t N = I.nc;
  const auto& V = m.volumes();
  const auto& V0 = m.old_volumes();
  double h[3], Am[3];
  for (int a = 0; a < 3; ++a) h[a] = (m.box().hi[a] - m.box().lo[a]) / I.n[a];
  // The faces' areas averaged over the move, the area the swept volume was integrated over
  // (structured_mesh.cpp): u . A_mean - swept / dt vanishes exactly for a fluid moving with
  // the mesh, where u . A_new would leave a spurious flux u dA / 2 per face.
  for (int a = 0; a < 3; ++a) {
    const int p = (a + 1) % 3, q = (a + 2) % 3;
    const double hp = I.h_prev[p], hq = I.h_prev[q], dp = h[p] - hp, dq = h[q] - hq;
    Am[a] = hp * hq + 0.5 * (hp * dq + dp * hq) + dp * dq / 3;
  }

  // Old mass and the density the momentum matrix uses (lagged: Eq. 18 with p^n).
  for (std::size_t c = 0; c < N; ++c) {
    I.rho[c] = o.rho0 + o.C_f * I.p[c];
    I.afv[c] = s.af[c] * V[c];
    I.m_old[c] = I.rho[c] * s.af_old[c] * V0[c];
    // m_old - rho0 a_f V_new without the cancellation of rho0 against C_f p (~1e-7 of it):
    // the pressure keeps its full precision.
    I.excess[c] = o.rho0 * (s.af_old[c] * V0[c] - I.afv[c]) + o.C_f * I.p[c] * s.af_old[c] * V0[c];
  }

  // Momentum matrix (Eq. 17) and the pressure-free right-hand side b0.
  double* Mv = I.M.valuePtr();
  std::fill(Mv, Mv + I.M.nonZeros(), 0.0);
  for (std::size_t c = 0; c < N; ++c) {
    Mv[I.diag_at[c]] += I.rho[c] * I.afv[c] / dt + s.B[c] * V[c];
    for (int d = 0; d < 3; ++d) I.b0[d][c] = I.m_old[c] * I.u[d][c] / dt + s.S[d][c] * V[c];
  }
  for (int a = 0; a < 3; ++a) {
    std::size_t q = 0;
    for (const auto& F : I.faces[a]) {
      const double A = m.face_areas(a)[F.f];
      const double ph = I.phi[a][F.f];
      if (F.side < 0) {
        const auto& at = I.pair_at[a][q++];
        if (o.convection) {  // upwind, phi from lo to hi
          Mv[at[0]] += std::max(ph, 0.0);
          Mv[at[1]] += std::min(ph, 0.0);
          Mv[at[3]] += std::max(-ph, 0.0);
          Mv[at[2]] += std::min(-ph, 0.0);
        }
        if (o.viscous) {
          const double k = o.mu * 0.5 * (s.af[F.lo] + s.af[F.hi]) * A / h[a];
          Mv[at[0]] += k, Mv[at[3]] += k, Mv[at[1]] -= k, Mv[at[2]] -= k;
        }
        continue;
      }
      const std::size_t c = std::size_t(F.side == 0 ? F.hi : F.lo);
      if (o.faces[a][F.side].drained) {
        // zero-gradient velocity: the face carries u_P out (or in)
        if (o.convection) Mv[I.diag_at[c]] += F.side == 0 ? -ph : ph;
      } else if (o.viscous) {
        // no-slip at the wall's velocity: normal component swept / (A dt), tangential 0
        const double k = o.mu * s.af[c] * A / (0.5 * h[a]);
        Mv[I.diag_at[c]] += k;
        I.b0[a][c] += k * m.swept(a)[F.f] / (Am[a] * dt);
      }
    }
  }
  for (std::size_t c = 0; c < N; ++c) {
    I.aP[c] = Mv[I.diag_at[c]];
    // Only an inflow through a drained face lowers it (zero-gradient u carried in).
    if (!(I.aP[c] > 0 && finite(I.aP[c])))
      throw RunError(I.err("the momentum matrix's diagonal is " + number(I.aP[c]) + " in cell " + std::to_string(c) +
                           ": the inflow through a drained face exceeds the cell's fluid mass per step; "
                           "reduce dt (couple more often)"));
  }

  // Predictor with the old pressure gradient.
  I.stats = PisoStats{};
  I.gauss_grad(m, I.p, I.grad);
  {
    Eigen::BiCGSTAB<SpMat, Eigen::DiagonalPreconditioner<double>> solver;
    solver.setTolerance(o.momentum_tolerance);
    solver.setMaxIterations(o.max_iterations);
    solver.compute(I.M);
    for (int d = 0; d < 3; ++d) {
      for (std::size_t c = 0; c < N; ++c) I.rhs[Eigen::Index(c)] = I.b0[d][c] - I.afv[c] * I.grad[d][c];
      for (std::size_t c = 0; c < N; ++c) I.x[Eigen::Index(c)] = I.u[d][c];
      I.tmp = solver.solveWithGuess(I.rhs, I.x);
      if (solver.info() != Eigen::Success || !I.tmp.allFinite())
        throw RunError(I.err("the momentum predictor (u_" + std::string(1, "xyz"[d]) + ") did not reach the relative residual " +
                             number(o.momentum_tolerance) + " in " + std::to_string(o.max_iterations) +
                             " iterations (reached " + number(solver.error()) + " after " +
                             std::to_string(solver.iterations()) + "); reduce dt or raise max_iterations"));
      I.stats.momentum_iterations = std::max(I.stats.momentum_iterations, int(solver.iterations()));
      I.stats.momentum_residual = std::max(I.stats.momentum_residual, solver.error());
      for (std::size_t c = 0; c < N; ++c) I.u[d][c] = I.tmp[Eigen::Index(c)];
    }
  }

  // PISO correctors: HbyA from the current u, the pressure equation, flux, velocity.
  Eigen::ConjugateGradient<SpMat, Eigen::Lower | Eigen::Upper, Eigen::DiagonalPreconditioner<double>> cg;
  cg.setTolerance(o.pressure_tolerance);
  cg.setMaxIterations(o.max_iterations);
  double* Pv = I.P.valuePtr();
  for (int corr = 0; corr < o.correctors; ++corr) {
    for (int d = 0; d < 3; ++d) {
      for (std::size_t c = 0; c < N; ++c) I.x[Eigen::Index(c)] = I.u[d][c];
      I.tmp = I.M * I.x;  // H = b0 - sum_N a_N u_N = b0 - (M u - a_P u)
      for (std::size_t c = 0; c < N; ++c)
        I.hbya[d][c] = (I.b0[d][c] - I.tmp[Eigen::Index(c)] + I.aP[c] * I.u[d][c]) / I.aP[c];
    }
    for (std::size_t c = 0; c < N; ++c) I.D[c] = I.afv[c] / I.aP[c];

    std::fill(Pv, Pv + I.P.nonZeros(), 0.0);
    for (std::size_t c = 0; c < N; ++c) {
      Pv[I.diag_at[c]] = o.C_f * I.afv[c] / dt;
      I.rhs[Eigen::Index(c)] = I.excess[c] / dt;
    }
    // Each face's flux is phi = F - k (p_hi - p_lo) (towards +axis); F, k kept in phi / tmp.
    for (int a = 0; a < 3; ++a) {
      std::size_t q = 0;
      for (const auto& F : I.faces[a]) {
        const double A = Am[a], sw = m.swept(a)[F.f] / dt;
        if (F.side < 0) {
          const auto& at = I.pair_at[a][q++];
          const double rf = 0.5 * (I.rho[F.lo] + I.rho[F.hi]);
          const double af = 0.5 * (s.af[F.lo] + s.af[F.hi]);
          const double Df = 0.5 * (I.D[F.lo] + I.D[F.hi]);
          const double Fx = rf * af * (0.5 * (I.hbya[a][F.lo] + I.hbya[a][F.hi]) * A - sw);
          const double k = rf * af * Df * A / h[a];
          Pv[at[0]] += k, Pv[at[3]] += k, Pv[at[1]] -= k, Pv[at[2]] -= k;
          I.rhs[F.lo] -= Fx;
          I.rhs[F.hi] += Fx;
          I.phi[a][F.f] = Fx;  // the explicit part, completed after the solve
          continue;
        }
        const FaceCondition& fc = o.faces[a][F.side];
        const std::size_t c = std::size_t(F.side == 0 ? F.hi : F.lo);
        if (!fc.drained) {
          I.phi[a][F.f] = 0;  // sealed: no flux relative to the moving wall
          continue;
        }
        const double sg = F.side == 0 ? -1.0 : 1.0;  // outward normal along the axis
        const double rb = o.rho0 + o.C_f * fc.p;
        const double Fout = rb * s.af[c] * sg * (I.hbya[a][c] * A - sw);
        const double k = rb * s.af[c] * I.D[c] * A / (0.5 * h[a]);
        Pv[I.diag_at[c]] += k;
        I.rhs[Eigen::Index(c)] += k * fc.p - Fout;
        I.phi[a][F.f] = sg * Fout;
      }
    }
    for (std::size_t c = 0; c < N; ++c) I.x[Eigen::Index(c)] = I.p[c];
    cg.compute(I.P);
    I.tmp = cg.solveWithGuess(I.rhs, I.x);
    if (cg.info() != Eigen::Success || !I.tmp.allFinite())
      throw RunError(I.err("the pressure equation (corrector " + std::to_string(corr + 1) +
                           ") did not reach the relative residual " + number(o.pressure_tolerance) + " in " +
                           std::to_string(o.max_iterations) + " iterations (reached " + number(cg.error()) +
                           " after " + std::to_string(cg.iterations()) +
                           "); reduce dt or raise max_iterations / pressure_tolerance"));
    I.stats.pressure_iterations.push_back(int(cg.iterations()));
    I.stats.pressure_residual.push_back(cg.error());
    for (std::size_t c = 0; c < N; ++c) I.p[c] = I.tmp[Eigen::Index(c)];

    // Complete the fluxes with the new pressure (same rho_f, D_f as the matrix).
    for (int a = 0; a < 3; ++a)
      for (const auto& F : I.faces[a]) {
        const double A = Am[a];
        if (F.side < 0) {
          const double rf = 0.5 * (I.rho[F.lo] + I.rho[F.hi]);
          const double af = 0.5 * (s.af[F.lo] + s.af[F.hi]);
          const double Df = 0.5 * (I.D[F.lo] + I.D[F.hi]);
          I.phi[a][F.f] -= rf * af * Df * A / h[a] * (I.p[F.hi] - I.p[F.lo]);
        } else if (o.faces[a][F.side].drained) {
          const std::size_t c = std::size_t(F.side == 0 ? F.hi : F.lo);
          const double pb = o.faces[a][F.side].p;
          const double rb = o.rho0 + o.C_f * pb;
          const double sg = F.side == 0 ? -1.0 : 1.0;
          I.phi[a][F.f] -= sg * rb * s.af[c] * I.D[c] * A / (0.5 * h[a]) * (pb - I.p[c]);
        }
      }
    I.gauss_grad(m, I.p, I.grad);
    for (int d = 0; d < 3; ++d)
      for (std::size_t c = 0; c < N; ++c) I.u[d][c] = I.hbya[d][c] - I.D[c] * I.grad[d][c];
    for (std::size_t c = 0; c < N; ++c) I.rho[c] = o.rho0 + o.C_f * I.p[c];
  }
  I.check_state("after the step");

  // Continuity error and mass with the final fields (Eq. 16 per cell).
  {
    std::vector<double>& div = I.D;  // reuse: net outward flux per cell
    std::fill(div.begin(), div.end(), 0.0);
    for (int a = 0; a < 3; ++a)
      for (const auto& F : I.faces[a]) {
        if (F.lo >= 0) div[F.lo] += I.phi[a][F.f];
        if (F.hi >= 0) div[F.hi] -= I.phi[a][F.f];
      }
    double imb = 0, mass = 0;
    for (std::size_t c = 0; c < N; ++c) {
      const double mn = I.rho[c] * I.afv[c];
      imb += std::abs(o.C_f * I.p[c] * I.afv[c] - I.excess[c] + dt * div[c]);
      mass += mn;
    }
    I.mass = mass;
    I.stats.fluid_mass = mass;
    I.stats.continuity_error = imb / mass;
  }
  const auto L = I.limits(m);
  I.stats.courant = dt * L.rate;
  I.stats.acoustic_courant = L.h < std::numeric_limits<double>::infinity() ? dt / (L.h * std::sqrt(o.C_f)) : 0.0;

  // Output: p, u, grad p and the walls' mean pressures.
  out.resize(N);
  out.p = I.p;
  for (int d = 0; d < 3; ++d) out.u[d] = I.u[d], out.gradp[d] = I.grad[d];
  for (int a = 0; a < 3; ++a)
    for (int side = 0; side < 2; ++side) {
      const FaceCondition& fc = o.faces[a][side];
      if (fc.drained) {
        out.wall_p[a][side] = fc.p;
        continue;
      }
      double sum = 0, area = 0;
      for (const auto& F : I.faces[a])
        if (F.side == side) {
          const std::size_t c = std::size_t(side == 0 ? F.hi : F.lo);
          const double A = m.face_areas(a)[F.f];
          sum += A * (I.p[c] + I.grad[a][c] * (side == 0 ? -0.5 : 0.5) * h[a]);
          area += A;
        }
      out.wall_p[a][side] = sum / area;
    }
  for (int a = 0; a < 3; ++a) I.h_prev[a] = h[a];
}

namespace {

json bytes_of(const std::vector<double>& v) {
  std::vector<std::uint8_t> b(v.size() * sizeof(double));
  if (!v.empty()) std::memcpy(b.data(), v.data(), b.size());
  return json::binary(std::move(b));
}

void doubles_from(const json& j, const char* key, std::vector<double>& v, const std::string& who) {
  const auto& b = j.at(key).get_binary();
  if (b.size() % sizeof(double) != 0)
    throw InputError(who + ": the saved state's " + key + " holds " + std::to_string(b.size()) +
                     " bytes, not a whole number of doubles; the checkpoint is corrupt");
  v.resize(b.size() / sizeof(double));
  if (!v.empty()) std::memcpy(v.data(), b.data(), b.size());
}

}  // namespace

json PisoCore::save() const {
  const Impl& I = *d_;
  if (!I.ready) throw RunError(I.err("save before initialise; nothing to save"));
  json j{{"format", "grainlab.piso_core/1"}, {"mass", I.mass}};
  j["p"] = bytes_of(I.p);
  j["h"] = bytes_of(std::vector<double>(I.h_prev.begin(), I.h_prev.end()));
  for (int d = 0; d < 3; ++d) {
    j[std::string("u") + "xyz"[d]] = bytes_of(I.u[d]);
    j[std::string("phi") + "xyz"[d]] = bytes_of(I.phi[d]);
  }
  return j;
}

void PisoCore::load(const json& j) {
  Impl& I = *d_;
  try {
    if (j.at("format").get<std::string>() != "grainlab.piso_core/1")
      throw InputError(I.o.who + ": the saved fluid state has format '" + j.at("format").get<std::string>() +
                       "', expected grainlab.piso_core/1");
    doubles_from(j, "p", I.p, I.o.who);
    for (int d = 0; d < 3; ++d) {
      doubles_from(j, (std::string("u") + "xyz"[d]).c_str(), I.u[d], I.o.who);
      doubles_from(j, (std::string("phi") + "xyz"[d]).c_str(), I.phi[d], I.o.who);
      if (I.u[d].size() != I.p.size())
        throw InputError(I.o.who + ": the saved state's velocity and pressure differ in length");
    }
    I.mass = j.at("mass").get<double>();
    std::vector<double> h;
    doubles_from(j, "h", h, I.o.who);
    if (h.size() != 3) throw InputError(I.o.who + ": the saved state's cell sizes are not 3 values");
    for (int a = 0; a < 3; ++a) I.h_prev[a] = h[a];
  } catch (const json::exception& e) {
    throw InputError(I.o.who + ": the saved fluid state is incomplete (" + e.what() + ")");
  }
  I.nc = 0;  // rebuild the patterns on the next advance
  I.n = {0, 0, 0};
  I.ready = true;
  I.stats = PisoStats{};
  I.stats.fluid_mass = I.mass;
}

}  // namespace grainlab::fluid
