// grainlab_darcy_core (plugins/fluid/cvode_compressible, docs/fluid-darcy.md): the Darcy
// pore-pressure equation on the moving mesh, with SolidCells built by hand (no particles).
#include <gtest/gtest.h>

#include "terzaghi.hpp"

#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>

#include "darcy_core.hpp"
#include "grainlab/errors.hpp"

using namespace grainlab;
using namespace grainlab::fluid;
using mesh::Box;
using mesh::StructuredMesh;

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

SolidCells uniform_solid(std::size_t n, double af, double B) {
  SolidCells s;
  s.af.assign(n, af);
  s.af_old = s.af;
  s.B.assign(n, B);
  for (int d = 0; d < 3; ++d) s.vs[d].assign(n, 0.0), s.S[d].assign(n, 0.0);
  return s;
}

// B from the permeability: k = mu a_f^2 / B.
double B_of(double k, double mu, double af) { return mu * af * af / k; }

double pore_volume(const StructuredMesh& m, const SolidCells& s) {
  double v = 0;
  for (std::size_t c = 0; c < m.cells(); ++c) v += s.af[c] * m.volumes()[c];
  return v;
}

using test::terzaghi_p;  // terzaghi.hpp
using test::terzaghi_U;

struct TerzaghiErrors {
  double p = 0, U = 0;  // max over the time factors of the max-norm error / p0 and |U - U_exact|
};

// A column of n cells along x, drained at x = H (p = 0), sealed elsewhere, c_v = 1 m^2/s.
TerzaghiErrors terzaghi(int n, const std::string& solver) {
  const double H = 1, af = 0.4, p0 = 1e3;
  DarcyOptions o;
  o.linear_solver = solver;
  o.rtol = 1e-10, o.atol = 1e-10 * p0;  // time error well below the 64-cell space error (~1e-5)
  o.faces[0][1].drained = true;
  o.who = "/components/terzaghi";
  const double K_f = o.rho0 / o.C_f, cv = 1.0;
  const double k = cv * o.mu * af / K_f;
  StructuredMesh m({n, 1, 1}, Box{{0, 0, 0}, {H, 0.1, 0.1}});
  SolidCells s = uniform_solid(m.cells(), af, B_of(k, o.mu, af));
  DarcyCore core(o);
  core.initialise(m, s, p0);
  FluidCells out;
  TerzaghiErrors e;
  double t = 0;
  for (double T : {0.05, 0.1, 0.2, 0.5, 1.0}) {
    core.advance(m, s, T * H * H / cv - t, out);  // the mesh still: swept volumes stay 0
    t = T * H * H / cv;
    double mean = 0;
    for (int i = 0; i < n; ++i) {
      const double z = H - m.centres(0)[i];  // distance from the drained face
      e.p = std::max(e.p, std::abs(out.p[i] / p0 - terzaghi_p(z / H, T)));
      mean += out.p[i] / n;
    }
    e.U = std::max(e.U, std::abs((1 - mean / p0) - terzaghi_U(T)));
  }
  return e;
}

void terzaghi_convergence(const std::string& solver) {
  const TerzaghiErrors e16 = terzaghi(16, solver), e32 = terzaghi(32, solver), e64 = terzaghi(64, solver);
  const double o1 = std::log2(e16.p / e32.p), o2 = std::log2(e32.p / e64.p);
  const double u1 = std::log2(e16.U / e32.U), u2 = std::log2(e32.U / e64.U);
  std::printf("[terzaghi %s] max |p - p_T| / p0: 16 %.3e, 32 %.3e, 64 %.3e (orders %.3f, %.3f); "
              "|U - U_T|: %.3e, %.3e, %.3e (orders %.3f, %.3f)\n",
              solver.c_str(), e16.p, e32.p, e64.p, o1, o2, e16.U, e32.U, e64.U, u1, u2);
  // Second order: the two-point flux, the half-cell Dirichlet face and the cell-centred
  // storage are each O(h^2); 1.8 leaves room for the pre-asymptotic 16-cell mesh.
  EXPECT_GT(o1, 1.8);
  EXPECT_GT(o2, 1.8);
  EXPECT_GT(u1, 1.8);
  EXPECT_GT(u2, 1.8);
  // Absolute accuracy on 64 cells: (1/64)^2 ~ 2.4e-4 times the error constant (< 1); the
  // nonlinear EOS and rho-weighted fluxes deviate from the linear theory by C_f p0 = 4.4e-7.
  EXPECT_LT(e64.p, 2.5e-4);
  EXPECT_LT(e64.U, 2.5e-4);
}

}  // namespace

// a. Terzaghi consolidation on a fixed skeleton, both linear solvers.
TEST(DarcyCore, TerzaghiSecondOrderKlu) { terzaghi_convergence("klu"); }
TEST(DarcyCore, TerzaghiSecondOrderSpgmr) { terzaghi_convergence("spgmr"); }

// Steady Darcy flow through two layers in series (k and k / 4, the interface on a face),
// reservoirs at 1 kPa and 0 on the x faces: the two-point flux with harmonic face k is
// exact for this piecewise-linear profile, so p, grad p, u and the walls' pressures are
// checked against it.
TEST(DarcyCore, SteadyLayeredFlowIsDarcysLaw) {
  const int n = 16;
  const double H = 1, af = 0.4, p_in = 1e3, k1 = 2.64e-13, k2 = k1 / 4;  // c_v = 1 and 1/4 m^2/s
  DarcyOptions o;
  o.faces[0][0] = {true, p_in};
  o.faces[0][1] = {true, 0.0};
  o.rtol = 1e-10, o.atol = 1e-9;
  StructuredMesh m({n, 1, 1}, Box{{0, 0, 0}, {H, 0.1, 0.1}});
  SolidCells s = uniform_solid(m.cells(), af, 0);
  for (int i = 0; i < n; ++i) s.B[i] = B_of(i < n / 2 ? k1 : k2, o.mu, af);
  DarcyCore core(o);
  core.initialise(m, s, 0.0);
  FluidCells out;
  for (int i = 0; i < 4; ++i) core.advance(m, s, 10.0, out);  // 40 diffusion times of the slow layer
  // Exact: q = p_in / (mu (H/2 / k1 + H/2 / k2)), p linear in each layer.
  const double q = p_in / (o.mu * (0.5 * H / k1 + 0.5 * H / k2));
  auto p_exact = [&](double x) {
    return x < H / 2 ? p_in - o.mu * q * x / k1 : p_in - o.mu * q * (H / 2 / k1 + (x - H / 2) / k2);
  };
  // Allowance 1e-5 of p_in: the mass flux, not the volume flux, is uniform, and rho varies by
  // C_f p_in = 4.4e-7 along the column; the time error after 40 diffusion times is nil.
  double worst = 0;
  for (int i = 0; i < n; ++i) worst = std::max(worst, std::abs(out.p[i] - p_exact(m.centres(0)[i])));
  std::printf("[steady] max |p - p_exact| = %.3e Pa of %.0f Pa\n", worst, p_in);
  for (int i = 0; i < n; ++i) {
    EXPECT_NEAR(out.p[i], p_exact(m.centres(0)[i]), 1e-5 * p_in) << "cell " << i;
    if (i == n / 2 - 1 || i == n / 2) continue;  // Gauss gradients straddle the kink
    const double k = i < n / 2 ? k1 : k2;
    const double g = -o.mu * q / k;
    EXPECT_NEAR(out.gradp[0][i], g, 1e-5 * std::abs(g)) << "cell " << i;
    EXPECT_NEAR(out.u[0][i], q / af, 1e-5 * q / af) << "cell " << i;  // u = v_s + q / a_f, v_s = 0
    EXPECT_EQ(out.gradp[1][i], 0.0);
  }
  EXPECT_EQ(out.wall_p[0][0], p_in);
  EXPECT_EQ(out.wall_p[0][1], 0.0);
  double mean = 0;
  for (int i = 0; i < n; ++i) mean += out.p[i] / n;
  EXPECT_NEAR(out.wall_p[1][0], mean, 1e-12 * p_in);  // sealed: the cells' own pressures
}

namespace {

// A sealed cube of side L on n^3 cells whose solid moves with the mesh (affine: its volume
// per cell fixed, the cells' mean velocity the mesh's at their centres), the box moved by
// `move` before each of `couplings` intervals of 1e-4 s. Per interval: the pore-volume mean
// pressure, the lumped answer (M / V_p - rho0) / C_f, the largest |p - mean|, the mass.
struct AffineStep {
  double mean = 0, lumped = 0, spread = 0, mass = 0, mass0 = 0;
  FluidCells out;
};
template <class Move>
std::vector<AffineStep> affine_box(int n, double k, int couplings, Move&& move) {
  const double L = 8e-3, af0 = 0.4, dt = 1e-4;
  DarcyOptions o;
  o.who = "/components/sealed";
  StructuredMesh m({n, n, n}, Box{{0, 0, 0}, {L, L, L}});
  SolidCells s = uniform_solid(m.cells(), af0, B_of(k, o.mu, af0));
  std::vector<double> Vs(m.cells());
  for (std::size_t c = 0; c < m.cells(); ++c) Vs[c] = (1 - af0) * m.volumes()[c];
  DarcyCore core(o);
  core.initialise(m, s, 0.0);
  const double M0 = core.fluid_mass();
  Box box = m.box();
  std::vector<AffineStep> steps;
  for (int step = 0; step < couplings; ++step) {
    std::array<std::vector<double>, 3> old_centres{m.centres(0), m.centres(1), m.centres(2)};
    move(box, L);
    m.move_to(box);
    s.af_old = s.af;
    for (std::size_t c = 0; c < m.cells(); ++c) {
      s.af[c] = 1 - Vs[c] / m.volumes()[c];
      const auto ijk = m.ijk(c);
      for (int a = 0; a < 3; ++a) s.vs[a][c] = (m.centres(a)[ijk[a]] - old_centres[a][ijk[a]]) / dt;
    }
    AffineStep r;
    core.advance(m, s, dt, r.out);
    const double Vp = pore_volume(m, s);
    r.lumped = (M0 / Vp - o.rho0) / o.C_f;
    for (std::size_t c = 0; c < m.cells(); ++c) r.mean += r.out.p[c] * s.af[c] * m.volumes()[c] / Vp;
    for (std::size_t c = 0; c < m.cells(); ++c) r.spread = std::max(r.spread, std::abs(r.out.p[c] - r.mean));
    r.mass = core.fluid_mass(), r.mass0 = M0;
    steps.push_back(std::move(r));
  }
  return steps;
}

// 64 eps K_f: the subtraction m / V_f - rho0 rounds by eps rho0 / C_f = 5e-7 Pa per cell;
// 64 of them allow for the sums.
const double kPressureRoundOff = 64 * kEps * 1000 / 4.4e-7;

}  // namespace

// b. A sealed box compressed along z in 5 couplings (0.1 % volume strain in all), the
// solid moving with the mesh (its volume per cell fixed): the lumped answer, uniformly.
TEST(DarcyCore, SealedCompressionIsLumped) {
  const auto steps = affine_box(8, 1e-11, 5, [](Box& b, double L) { b.hi[2] -= 2e-4 * L; });
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const AffineStep& r = steps[i];
    // Exact up to round-off: sum_c p_c V_f,c = (M - rho0 V_p) / C_f identically for the
    // linear EOS.
    EXPECT_NEAR(r.mean, r.lumped, kPressureRoundOff) << "coupling " << i;
    // Uniform: nothing drives a gradient (every face's solid flux equals its swept volume
    // to round-off), so the spread is round-off too.
    EXPECT_LT(r.spread, kPressureRoundOff) << "coupling " << i;
    // Mass: every interior flux leaves one cell and enters the next; sealed faces carry
    // none. 16 eps relative covers the per-cell mass <-> state conversions.
    EXPECT_NEAR(r.mass, r.mass0, 16 * kEps * r.mass0) << "coupling " << i;
    for (int a = 0; a < 3; ++a)
      for (int side = 0; side < 2; ++side) EXPECT_NEAR(r.out.wall_p[a][side], r.mean, kPressureRoundOff);
  }
  const AffineStep& last = steps.back();
  std::printf("[sealed] p = %.6f Pa, lumped %.6f Pa, spread %.3e Pa, mass error %.3e\n", last.mean, last.lumped,
              last.spread, last.mass / last.mass0 - 1);
  EXPECT_GT(last.out.p[0], 5e6);  // 0.1 % of the volume, all from the pores: dV_p / V_p / C_f = 5.7 MPa
}

TEST(DarcyCore, AffineSolidUnderTransverseStrainDrivesNoFlow) {
  // The true triaxial's deformation: z compressed, x extended, the solid moving with the
  // mesh. No fluid crosses a face relative to the solid, so every cell keeps its lumped
  // pressure whatever the permeability; here k is tiny (1e-18 m^2), so a spurious face
  // flux would stay as a spread instead of evening out. With the face area of the
  // interval's end in (v_s . A) the spread was 69 kPa (dx dA / 2 per face); the mean area
  // over the move (the swept volume's) removes it. Tolerance: the sealed test's.
  const auto steps = affine_box(4, 1e-18, 5, [](Box& b, double L) {
    b.hi[2] -= 2e-3 * L;  // 0.2 % per coupling on z, 0.1 % out on x
    b.hi[0] += 1e-3 * L;
  });
  for (std::size_t i = 0; i < steps.size(); ++i) {
    EXPECT_NEAR(steps[i].mean, steps[i].lumped, kPressureRoundOff) << "coupling " << i;
    EXPECT_LT(steps[i].spread, kPressureRoundOff) << "coupling " << i;
  }
  std::printf("[affine] p = %.6f Pa, spread %.3e Pa\n", steps.back().mean, steps.back().spread);
}

namespace {
// 4 x 4 x 8 cells, sealed, the mesh still; the solid in the lower half (k < 4) moves up at v.
struct Converging {
  StructuredMesh m{{4, 4, 8}, Box{{0, 0, 0}, {4e-3, 4e-3, 8e-3}}};
  SolidCells s;
  double v;
  Converging(double B, double v_up) : v(v_up) {
    s = uniform_solid(m.cells(), 0.4, B);
    for (std::size_t c = 0; c < m.cells(); ++c)
      if (m.ijk(c)[2] < 4) s.vs[2][c] = v;
  }
  double layer_mean(const std::vector<double>& f, int kz) const {
    double x = 0;
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 4; ++i) x += f[m.index(i, j, kz)] / 16;
    return x;
  }
};
}  // namespace

// c. Non-uniform solid motion: the solid carries its pore fluid across the still mesh.
TEST(DarcyCore, ConvergingSolidCarriesFluid) {
  DarcyOptions o;
  o.who = "/components/converging";
  const double dt = 1e-3, h = 1e-3;
  // No diffusion to speak of (B = 1e18: dt c_v / h^2 ~ 1e-6): each layer's mass changes by
  // the solid's fluid flux alone. v dt / h = 1e-6 of the cell.
  {
    Converging sc(1e18, 1e-6);
    DarcyCore core(o);
    core.initialise(sc.m, sc.s, 0.0);
    const std::vector<double> m0 = core.masses();
    const double M0 = core.fluid_mass();
    FluidCells out;
    core.advance(sc.m, sc.s, dt, out);
    // A full flux in or out: dm / m = v dt / h = 1e-6, dp = rho0 (dm / m) / C_f = 2273 Pa.
    const double dp = o.rho0 * sc.v * dt / h / o.C_f;
    // Expected: the bottom layer loses a full flux (the wall carries none in), the two
    // layers around z = 4 mm gain half each (the face's mean solid velocity is v / 2).
    // Allowance 1e-5 relative: density change over the interval (C_f dp ~ 1e-6) and the
    // residual Darcy leak (dt c_v / h^2 ~ 1e-6).
    EXPECT_NEAR(sc.layer_mean(out.p, 0), -dp, 1e-5 * dp);
    EXPECT_NEAR(sc.layer_mean(out.p, 3), dp / 2, 1e-5 * dp);
    EXPECT_NEAR(sc.layer_mean(out.p, 4), dp / 2, 1e-5 * dp);
    EXPECT_NEAR(sc.layer_mean(out.p, 1), 0, 1e-5 * dp);
    EXPECT_NEAR(sc.layer_mean(out.p, 6), 0, 1e-5 * dp);
    const double A = 1e-6, rho_af = o.rho0 * 0.4;
    EXPECT_NEAR(core.masses()[0] - m0[0], -rho_af * sc.v * A * dt, 1e-5 * rho_af * sc.v * A * dt);
    EXPECT_NEAR(core.fluid_mass(), M0, 16 * kEps * M0);  // interior fluxes cancel pairwise
  }
  // With diffusion (cell diffusion time h^2 / c_v = dt): the pressure peaks where the solid
  // converges and dips where it leaves the wall; the fluid flows out of the convergence
  // zone, up into the still half, and lags behind the solid below it; mass exact.
  for (const std::string solver : {"klu", "spgmr"}) {
    const double cv = h * h / dt, af = 0.4;
    const double B = af * o.rho0 / (cv * o.C_f);
    Converging sc(B, 1e-6);
    o.linear_solver = solver;
    DarcyCore core(o);
    core.initialise(sc.m, sc.s, 0.0);
    const double M0 = core.fluid_mass();
    FluidCells out;
    core.advance(sc.m, sc.s, dt, out);
    const double mid = std::min(sc.layer_mean(out.p, 3), sc.layer_mean(out.p, 4));
    EXPECT_GT(mid, 0);
    EXPECT_LT(sc.layer_mean(out.p, 0), 0);
    for (int kz = 0; kz < 8; ++kz) {
      if (kz != 3 && kz != 4) {
        EXPECT_LT(sc.layer_mean(out.p, kz), mid) << "layer " << kz;
      }
    }
    std::printf("[converging %s] mass error %.3e relative\n", solver.c_str(), core.fluid_mass() / M0 - 1);
    // KLU solves each Newton system to round-off, so the masses' sum (a linear invariant of
    // BDF) is kept to round-off. SPGMR stops at CVODE's linear tolerance, 0.05 x the
    // Newton tolerance (0.1 of the error weight rtol |p| + atol ~ 1e-3 Pa): per Newton
    // iteration ~5e-6 Pa x C_f / rho0 ~ 2e-15 relative; 1e-13 for the interval's ~20.
    EXPECT_NEAR(core.fluid_mass(), M0, (solver == "klu" ? 16 * kEps : 1e-13) * M0);
    EXPECT_GT(sc.layer_mean(out.u[2], 4), 0);
    EXPECT_LT(sc.layer_mean(out.u[2], 3), sc.v);
  }
}

namespace {
// The paper's stiff regime: 16^3 cells of 1 mm, K_f = 2.27 GPa, a_f = 0.39, k = 2.5e-9 m^2,
// mu = 1.5 mPa s (cell diffusion time h^2 / c_v = 1e-10 s), top drained, the box shortened
// along z at 0.1 m/s with the solid following it, plus a shear-like x motion of the solid.
struct Stiff {
  StructuredMesh m{{16, 16, 16}, Box{{0, 0, 0}, {16e-3, 16e-3, 16e-3}}};
  SolidCells s;
  DarcyOptions o;
  std::vector<double> Vs;
  static constexpr double dt = 5.2e-7, af0 = 0.39, k = 2.5e-9;
  explicit Stiff(const std::string& solver, double rtol = 1e-6, double atol = 1e-3) {
    o.linear_solver = solver, o.rtol = rtol, o.atol = atol;
    o.faces[2][1].drained = true;
    o.who = "/components/stiff";
    s = uniform_solid(m.cells(), af0, B_of(k, o.mu, af0));
    for (std::size_t c = 0; c < m.cells(); ++c) Vs.push_back((1 - af0) * m.volumes()[c]);
  }
  void move() {
    const std::vector<double> zc = m.centres(2);
    Box b = m.box();
    b.hi[2] -= 0.1 * dt;
    m.move_to(b);
    s.af_old = s.af;
    for (std::size_t c = 0; c < m.cells(); ++c) {
      const auto ijk = m.ijk(c);
      s.af[c] = 1 - Vs[c] / m.volumes()[c];
      s.vs[2][c] = (m.centres(2)[ijk[2]] - zc[ijk[2]]) / dt;
      s.vs[0][c] = 1e-3 * std::sin(std::numbers::pi * (ijk[0] + 0.5) / 16);  // diverging in x
    }
  }
};

std::vector<double> stiff_run(Stiff& st, int intervals, std::vector<DarcyStats>* stats, double* limit) {
  DarcyCore core(st.o);
  core.initialise(st.m, st.s, 1e4);  // 10 kPa to drain through the top
  FluidCells out;
  for (int i = 0; i < intervals; ++i) {
    st.move();
    core.advance(st.m, st.s, st.dt, out);
    if (stats) stats->push_back(core.stats());
  }
  if (limit) *limit = core.explicit_limit(st.m, st.s);
  return out.p;
}
}  // namespace

// d. Stiffness: CVODE steps thousands of explicit limits and stays accurate.
void stiff_interval(const std::string& solver) {
  {
    Stiff st(solver);
    std::vector<DarcyStats> stats;
    double limit = 0;
    const std::vector<double> p = stiff_run(st, 3, &stats, &limit);
    for (std::size_t i = 0; i < stats.size(); ++i) {
      const DarcyStats& x = stats[i];
      std::printf("[stiff %s] interval %zu: %.3f ms, steps %ld, order %d, last step %.3e s (%.0f x explicit "
                  "limit %.3e s), next %.3e s (%.0f x), rhs %ld, jac %ld, lsetups %ld, newton %ld, conv fails %ld, "
                  "err fails %ld, lin iters %ld\n",
                  solver.c_str(), i, 1e3 * x.seconds, x.steps, x.last_order, x.last_step, x.last_step / limit,
                  limit, x.next_step, x.next_step / limit, x.rhs_evals, x.jac_evals, x.lin_setups, x.nonlin_iters,
                  x.nonlin_conv_fails, x.err_test_fails, x.lin_iters);
    }
    // The paper's numbers: h^2 / c_v ~ 1e-10 s, so the explicit limit is h^2 / (6 c_v) ~ 2e-11 s.
    EXPECT_NEAR(limit, 1e-6 / (6 * 0.39 * 1000 / (B_of(2.5e-9, 1.5e-3, 0.39) * 4.4e-7)), 1e-3 * limit);
    // Warm intervals (started from the previous one's step): a handful of steps. The last
    // step is cut to land on the interval's end, so it is the step the error control chose
    // for the next one (next_step) that shows the stiffness: at least 5e3 explicit limits;
    // the cut last step still 100.
    for (std::size_t i = 1; i < stats.size(); ++i) {
      EXPECT_LE(stats[i].steps, 40) << solver << " interval " << i;
      EXPECT_GT(stats[i].next_step / limit, 5e3) << solver << " interval " << i;
      EXPECT_GT(stats[i].last_step / limit, 100) << solver << " interval " << i;
    }
    // Against a run 10^4 times tighter (SPGMR for both: the reference only has to be
    // accurate, and it is the cheaper one): the default tolerances' error is about
    // rtol |p| + atol, 1e-6 x 1e4 Pa + 1e-3 Pa; allow 100 times that for error growth.
    Stiff tight("spgmr", 1e-10, 1e-7);
    const std::vector<double> q = stiff_run(tight, 3, nullptr, nullptr);
    double err = 0, pmax = 0;
    for (std::size_t c = 0; c < p.size(); ++c) err = std::max(err, std::abs(p[c] - q[c])), pmax = std::max(pmax, std::abs(q[c]));
    std::printf("[stiff %s] max |p - p_tight| = %.3e Pa (max |p| %.3e Pa)\n", solver.c_str(), err, pmax);
    EXPECT_LT(err, 100 * (1e-6 * pmax + 1e-3));
    EXPECT_GT(pmax, 1.0);  // the compression keeps a pressure to check against
  }
}
TEST(DarcyCore, StiffIntervalFewStepsKlu) { stiff_interval("klu"); }
TEST(DarcyCore, StiffIntervalFewStepsSpgmr) { stiff_interval("spgmr"); }

// e. Guards: bad solid input, and CVODE giving up, end in RunError naming the component.
TEST(DarcyCore, GuardsThrowRunError) {
  DarcyOptions o;
  o.who = "/components/guard";
  StructuredMesh m({4, 4, 4}, Box{{0, 0, 0}, {4e-3, 4e-3, 4e-3}});
  SolidCells s = uniform_solid(m.cells(), 0.4, 1e6);
  DarcyCore core(o);
  core.initialise(m, s, 0.0);
  FluidCells out;
  auto message = [&](SolidCells bad, double dt = 1e-4) {
    try {
      core.advance(m, bad, dt, out);
    } catch (const RunError& e) {
      return std::string(e.what());
    }
    return std::string("no RunError");
  };
  SolidCells bad = s;
  bad.af[5] = 1.2;
  std::string w = message(bad);
  EXPECT_NE(w.find("/components/guard"), std::string::npos) << w;
  EXPECT_NE(w.find("a_f = 1.2 "), std::string::npos) << w;
  bad = s, bad.af_old[7] = 0;
  EXPECT_NE(message(bad).find("a_f = 0 "), std::string::npos);
  bad = s, bad.B[3] = 0;
  EXPECT_NE(message(bad).find("B = 0 "), std::string::npos);
  bad = s, bad.vs[1][2] = std::nan("");
  EXPECT_NE(message(bad).find("not finite"), std::string::npos);
  EXPECT_NE(message(s, -1).find("dt = -1 "), std::string::npos);
  DarcyOptions lu = o;
  lu.linear_solver = "lu";
  EXPECT_THROW(DarcyCore{lu}, InputError);
  EXPECT_THROW(core.load(json{{"format", "darcy_core/0"}}), InputError);

  // CVODE out of steps: the first stiff interval (cold start) in 2 steps.
  Stiff st("klu");
  st.o.max_steps = 2;
  try {
    stiff_run(st, 1, nullptr, nullptr);
    ADD_FAILURE() << "no RunError";
  } catch (const RunError& e) {
    const std::string x = e.what();
    EXPECT_NE(x.find("/components/stiff"), std::string::npos) << x;
    EXPECT_NE(x.find("CV_TOO_MUCH_WORK"), std::string::npos) << x;
    EXPECT_NE(x.find("max_steps"), std::string::npos) << x;
  }

  // The solid sweeps the bottom cell empty within the interval (v dt = 2 h): the density
  // goes through zero, the RHS refuses (recoverable), CVODE cuts the step until it gives up.
  {
    Converging sc(1e18, 2.0);
    DarcyCore c2(o);
    c2.initialise(sc.m, sc.s, 0.0);
    try {
      c2.advance(sc.m, sc.s, 1e-3, out);
      ADD_FAILURE() << "no RunError";
    } catch (const RunError& e) {
      const std::string x = e.what();
      EXPECT_NE(x.find("/components/guard"), std::string::npos) << x;
      EXPECT_NE(x.find("CVODE failed with CV_"), std::string::npos) << x;
      EXPECT_NE(x.find("density"), std::string::npos) << x;
      std::printf("[guard] %s\n", x.c_str());
    }
  }
}

// f. A checkpoint resumes bit for bit: N + M intervals equal N, save, load, M.
TEST(DarcyCore, SaveLoadBitIdentical) {
  for (const std::string solver : {"klu", "spgmr"}) {
    auto make = [&] {
      Stiff st(solver);
      st.m = StructuredMesh({6, 5, 4}, Box{{0, 0, 0}, {6e-3, 5e-3, 4e-3}});
      st.s = uniform_solid(st.m.cells(), Stiff::af0, B_of(Stiff::k, st.o.mu, Stiff::af0));
      st.Vs.clear();
      for (std::size_t c = 0; c < st.m.cells(); ++c) st.Vs.push_back((1 - Stiff::af0) * st.m.volumes()[c]);
      return st;
    };
    Stiff a = make(), b = make();
    DarcyCore ca(a.o), cb(b.o);
    ca.initialise(a.m, a.s, 1e4);
    cb.initialise(b.m, b.s, 1e4);
    FluidCells oa, ob;
    for (int i = 0; i < 3; ++i) a.move(), ca.advance(a.m, a.s, a.dt, oa), b.move(), cb.advance(b.m, b.s, b.dt, ob);
    const json saved = cb.save();
    DarcyCore resumed(b.o);
    resumed.load(json::from_cbor(json::to_cbor(saved)));  // through a binary checkpoint
    DarcyCore moved = std::move(ca);  // the uninterrupted run goes on in a moved-to core
    for (int i = 0; i < 3; ++i) a.move(), moved.advance(a.m, a.s, a.dt, oa), b.move(), resumed.advance(b.m, b.s, b.dt, ob);
    ASSERT_EQ(moved.masses().size(), resumed.masses().size());
    EXPECT_EQ(std::memcmp(moved.masses().data(), resumed.masses().data(), moved.masses().size() * sizeof(double)), 0)
        << solver;
    EXPECT_EQ(std::memcmp(oa.p.data(), ob.p.data(), oa.p.size() * sizeof(double)), 0) << solver;
    EXPECT_EQ(moved.stats().steps, resumed.stats().steps) << solver;
    EXPECT_GT(moved.stats().steps, 0);
  }
}
