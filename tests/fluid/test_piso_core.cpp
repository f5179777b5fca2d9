// grainlab_piso_core (plugins/fluid/piso_compressible, docs/fluid-piso.md): the PISO solver of
// Eqs. 16-18 on the moving mesh (Eq. 19) against exact answers. SolidCells by hand, no
// particles: an acoustic pulse, sealed compression, Darcy flow, Terzaghi consolidation, the
// guards and save/load.
#include <gtest/gtest.h>

#include "terzaghi.hpp"

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <numbers>

#include <omp.h>

#include "grainlab/errors.hpp"
#include "piso_core.hpp"

namespace {

using namespace grainlab;
using grainlab::fluid::FluidCells;
using grainlab::fluid::PisoCore;
using grainlab::fluid::PisoOptions;
using grainlab::fluid::SolidCells;
using grainlab::mesh::Box;
using grainlab::mesh::StructuredMesh;

SolidCells uniform_solids(std::size_t n, double af, double B) {
  SolidCells s;
  s.af.assign(n, af);
  s.af_old.assign(n, af);
  s.B.assign(n, B);
  for (int d = 0; d < 3; ++d) s.S[d].assign(n, 0.0), s.vs[d].assign(n, 0.0);
  return s;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const RunError& e) {
    return e.what();
  }
  return "";
}

// ---- a. Acoustic pulse ------------------------------------------------------------------
// A Gaussian pulse (sigma 10 cells, 1 kPa) in a sealed 4 m tube of 400 cells splits into
// two halves travelling at c = 1/sqrt(C_f). Returns the speeds of the two halves' centroids
// (right, left: positive away from x0) between t1 = 0.4 m / c and t2 = 1.4 m / c (the halves
// are 8 sigma apart at t1).
std::array<double, 2> pulse_speed(double af) {
  PisoOptions o;
  o.viscous = false;
  StructuredMesh m({400, 1, 1}, Box{{0, 0, 0}, {4, 0.01, 0.01}});
  const SolidCells s = uniform_solids(m.cells(), af, 0.0);
  const double x0 = 2, sigma = 0.1;
  std::vector<double> p0(m.cells());
  for (std::size_t c = 0; c < m.cells(); ++c) p0[c] = 1e3 * std::exp(-0.5 * std::pow((m.centre(c)[0] - x0) / sigma, 2));
  PisoCore core(o);
  core.initialise(m, s, p0);
  const double c = 1 / std::sqrt(o.C_f);
  const double dt = 0.5 * 0.01 / c;  // acoustic Courant 0.5
  FluidCells out;
  auto centroid = [&](bool right) {
    double w = 0, wx = 0;
    for (std::size_t q = 0; q < m.cells(); ++q)
      if ((m.centre(q)[0] > x0) == right) w += out.p[q], wx += out.p[q] * m.centre(q)[0];
    return wx / w;
  };
  double t = 0, xr = 0, xl = 0, t1 = 0;
  const int n1 = int(std::lround(0.4 / c / dt)), n2 = int(std::lround(1.4 / c / dt));
  for (int k = 1; k <= n2; ++k) {
    core.advance(m, s, dt, out);
    t += dt;
    if (k == n1) xr = centroid(true), xl = centroid(false), t1 = t;
  }
  return {(centroid(true) - xr) / (t - t1), (xl - centroid(false)) / (t - t1)};
}

TEST(PisoCore, AcousticPulseTravelsAtTheSpeedOfSound) {
  const double c = 1 / std::sqrt(4.4e-7);  // 1507.6 m/s
  const auto s1 = pulse_speed(1.0), s04 = pulse_speed(0.4);
  const double v1 = s1[0], v04 = s04[0];
  std::printf("acoustic pulse: c = %.6g m/s, a_f = 1: right %.6g m/s (%.3g), left %.6g m/s (%.3g); "
              "a_f = 0.4: %.6g m/s (%.3g of a_f = 1)\n", c, v1, v1 / c - 1, s1[1], s1[1] / c - 1, v04, v04 / v1 - 1);
  // Measured -4.7e-6. 1e-4: implicit Euler's phase error at k c dt = 0.05 (sigma = 10 cells,
  // Courant 0.5) is O((k c dt)^2) at most, and its damping is symmetric about the centroid;
  // a wrong factor in the pressure equation (a_f, rho, D) changes c by that factor.
  EXPECT_NEAR(v1 / c, 1.0, 1e-4);
  EXPECT_NEAR(s1[1] / c, 1.0, 1e-4);
  EXPECT_NEAR(s04[1] / c, 1.0, 1e-4);
  // A uniform a_f scales every term of Eqs. 16-17 alike: the same speed to round-off
  // (measured 5e-15; 1e-12 allows the solvers, stopping at 1e-10, one different iteration).
  EXPECT_NEAR(v04 / v1, 1.0, 1e-12);
}

// ---- b. Sealed compression of a fixed skeleton --------------------------------------------
TEST(PisoCore, SealedCompressionGivesTheLumpedPressureAndConservesMass) {
  PisoOptions o;
  const double L = 0.02;
  StructuredMesh m({8, 8, 8}, Box{{0, 0, 0}, {L, L, L}});
  const std::size_t N = m.cells();
  std::vector<double> Vs(N);  // solid volume per cell, carried with the mesh (fixed skeleton)
  SolidCells s = uniform_solids(N, 0.4, 0.0);
  for (std::size_t c = 0; c < N; ++c) {
    s.af[c] = s.af_old[c] = 0.35 + 0.1 * double(c % 7) / 6;  // non-uniform: 0.35-0.45
    Vs[c] = (1 - s.af[c]) * m.volumes()[c];
  }
  PisoCore core(o);
  core.initialise(m, s, 0.0);
  const double M0 = core.fluid_mass();
  double Vsol = 0;
  for (double v : Vs) Vsol += v;
  // 0.1 % volume strain in 40 steps of 1 us (each side moves by L 0.001 / 6), then 40 held.
  const double dt = 1e-6, step = L * 1e-3 / 6 / 40;
  FluidCells out;
  double worst_mass = 0;
  for (int k = 1; k <= 80; ++k) {
    const double d = step * std::min(k, 40);
    m.move_to(Box{{d, d, d}, {L - d, L - d, L - d}});
    for (std::size_t c = 0; c < N; ++c) {
      s.af_old[c] = s.af[c];
      s.af[c] = 1 - Vs[c] / m.volumes()[c];
    }
    core.advance(m, s, dt, out);
    worst_mass = std::max(worst_mass, std::abs(core.fluid_mass() / M0 - 1));
  }
  double Vbox = 1, pv = 0, vp = 0, pmean = 0;
  for (int a = 0; a < 3; ++a) Vbox *= m.box().hi[a] - m.box().lo[a];
  for (std::size_t c = 0; c < N; ++c) {
    const double v = s.af[c] * m.volumes()[c];
    pv += out.p[c] * v, vp += v, pmean += out.p[c] / double(N);
  }
  const double exact = (M0 / (Vbox - Vsol) - o.rho0) / o.C_f;
  double worst_wall = 0;
  for (int a = 0; a < 3; ++a)
    for (int side = 0; side < 2; ++side) worst_wall = std::max(worst_wall, std::abs(out.wall_p[a][side] / exact - 1));
  std::printf("sealed compression: exact %.9g Pa; relative errors: pore-weighted mean %.3g, cell mean %.3g, "
              "walls %.3g; mass drift %.3g, continuity error %.3g\n", exact, pv / vp / exact - 1,
              pmean / exact - 1, worst_wall, worst_mass, core.stats().continuity_error);
  // Mass conservation: the interior fluxes cancel, the sealed walls carry none, so the total
  // is exact up to the pressure residual (1e-10 of a right-hand side ~ C_f p a_f V / dt, i.e.
  // ~1e-13 of M per step: measured continuity error 1.4e-13) and round-off; 1e-12 over 80 steps.
  EXPECT_LT(worst_mass, 1e-12);
  // rho is linear in p (Eq. 18): the pore-weighted mean pressure is the lumped answer
  // whatever the waves do, up to the mass drift times rho0 / (C_f p) ~ 400: 1e-9.
  EXPECT_NEAR(pv / vp, exact, 1e-9 * exact);
  // The plain cell mean also carries the a_f weighting and the waves left after the held
  // 40 us (3 acoustic transits, damped by implicit Euler), whose fundamental averages out:
  // measured 4e-7 of the rise; 1e-5.
  EXPECT_NEAR(pmean, exact, 1e-5 * exact);
  // The walls sit at that mode's antinodes: stopping walls at 0.083 m/s sends rho c v =
  // 1.3e5 Pa, of which ~400 Pa (7e-5 of the rise) is left after 40 steps; 2e-4.
  for (int a = 0; a < 3; ++a)
    for (int side = 0; side < 2; ++side) EXPECT_NEAR(out.wall_p[a][side], exact, 2e-4 * exact) << a << side;
  EXPECT_GT(exact, 5e6);  // the test compresses: ~ K_f / n * 1e-3 = 5.7 MPa
}

// The same compression with the grains moving with the mesh (affinely, as Eq. 19 moves the
// nodes) and a stiff drag tying the fluid to them (S = B v_s): with a uniform a_f no fluid
// crosses a cell face relative to the mesh, so every cell must hold the lumped pressure at
// every step. Any inconsistency between the mesh flux and the volume change (the space
// conservation law) shows up as a non-uniform pressure.
TEST(PisoCore, FluidCarriedWithTheMeshHoldsTheLumpedPressureInEveryCell) {
  PisoOptions o;
  const double L = 0.02, af0 = 0.4, B = 1e13;
  StructuredMesh m({8, 8, 8}, Box{{0, 0, 0}, {L, L, L}});
  const std::size_t N = m.cells();
  SolidCells s = uniform_solids(N, af0, B);
  std::vector<double> Vs(N);
  for (std::size_t c = 0; c < N; ++c) Vs[c] = (1 - af0) * m.volumes()[c];
  PisoCore core(o);
  core.initialise(m, s, 0.0);
  const double M0 = core.fluid_mass();
  const double dt = 1e-6, step = L * 1e-3 / 6 / 40;
  FluidCells out;
  double first = 0, last = 0, exact = 0;
  for (int k = 1; k <= 40; ++k) {
    std::vector<mesh::Vec3> before(N);
    for (std::size_t c = 0; c < N; ++c) before[c] = m.centre(c);
    const double d = step * k;
    m.move_to(Box{{d, d, d}, {L - d, L - d, L - d}});
    for (std::size_t c = 0; c < N; ++c) {
      s.af_old[c] = s.af[c];
      s.af[c] = 1 - Vs[c] / m.volumes()[c];
      for (int a = 0; a < 3; ++a) {
        s.vs[a][c] = (m.centre(c)[a] - before[c][a]) / dt;  // the grains follow the mesh
        s.S[a][c] = B * s.vs[a][c];
      }
    }
    core.advance(m, s, dt, out);
    double Vbox = 1, Vsol = 0;
    for (int a = 0; a < 3; ++a) Vbox *= m.box().hi[a] - m.box().lo[a];
    for (double v : Vs) Vsol += v;
    exact = (M0 / (Vbox - Vsol) - o.rho0) / o.C_f;
    last = 0;
    for (std::size_t c = 0; c < N; ++c) last = std::max(last, std::abs(out.p[c] - exact));
    if (k == 1) first = last;
  }
  std::printf("carried compression: lumped %.9g Pa, worst cell deviation after step 1 %.3g Pa, after "
              "step 40 %.3g Pa (%.3g of the rise)\n", exact, first, last, last / exact);
  // What remains is the start-up: the fluid, at rest, lags the grains by rho a_f / (B dt) =
  // 4e-5 of their first move (measured 6.8 Pa; it scales as 1/B). It must
  // not grow: a mesh flux inconsistent with the volume change adds to it every step (with
  // the new face area in place of the move's mean area it grew by 1.4 Pa per step).
  EXPECT_LT(first, 5e-6 * exact);
  EXPECT_LT(last, first * 1.01);
}

// ---- c. Darcy limit -------------------------------------------------------------------------
TEST(PisoCore, DarcyColumnGivesTheSuperficialVelocityAndALinearPressure) {
  PisoOptions o;
  const double L = 0.1, af = 0.4, B = 1e9, p_in = 1e5;
  o.faces[0][0] = {true, p_in};
  o.faces[0][1] = {true, 0.0};
  o.max_acoustic_courant = 1e4;  // steady state wanted: big implicit steps
  StructuredMesh m({20, 1, 1}, Box{{0, 0, 0}, {L, 0.01, 0.01}});
  const SolidCells s = uniform_solids(m.cells(), af, B);
  PisoCore core(o);
  core.initialise(m, s, 0.0);
  const double Kf = o.rho0 / o.C_f, Td = L * L * B / (af * Kf);  // c_v = a_f K_f / B
  FluidCells out;
  for (int k = 0; k < 200; ++k) core.advance(m, s, Td / 20, out);  // 10 T_d: steady
  const double k_perm = o.mu * af * af / B, q = k_perm / o.mu * p_in / L;
  double worst_q = 0, worst_p = 0;
  for (std::size_t c = 0; c < m.cells(); ++c) {
    worst_q = std::max(worst_q, std::abs(af * out.u[0][c] / q - 1));
    worst_p = std::max(worst_p, std::abs(out.p[c] - p_in * (1 - m.centre(c)[0] / L)) / p_in);
  }
  std::printf("darcy: q = %.6g m/s, worst relative q error %.3g, worst p error %.3g of p_in\n", q,
              worst_q, worst_p);
  // 1e-4: the density varies by C_f p_in / rho0 = 4.4e-5 along the column (rho a_f u is
  // uniform, u is not), the side walls' no-slip drag is 8 mu a_f / (B h^2) ~ 5e-8 of B.
  EXPECT_LT(worst_q, 1e-4);
  EXPECT_LT(worst_p, 1e-4);
  EXPECT_EQ(out.wall_p[0][0], p_in);
  EXPECT_EQ(out.wall_p[0][1], 0.0);
  // The Gauss gradient with the held face pressures is exact for a linear p: the same 1e-4.
  for (std::size_t c = 0; c < m.cells(); ++c) EXPECT_NEAR(out.gradp[0][c] / (-p_in / L), 1.0, 1e-4) << c;
  // The convective Courant guard: the same column with a limit the Darcy flow exceeds.
  PisoOptions slow = o;
  slow.max_courant = 1e-9;
  PisoCore guarded(slow);
  guarded.initialise(m, s, 0.0);
  guarded.advance(m, s, Td / 20, out);  // u = 0 at the start: only the acoustic limit
  std::string msg;
  try {
    guarded.advance(m, s, Td / 20, out);
  } catch (const RunError& e) {
    msg = e.what();
  }
  EXPECT_NE(msg.find("convective Courant limit"), std::string::npos) << msg;
  EXPECT_NE(msg.find("raise max_courant"), std::string::npos) << msg;
}

// A column compressed by its drained top (a filter stone moving down at constant speed, the
// base fixed and sealed), the grains moving with the mesh, a stiff drag: once steady, the
// pore fluid the compression expels, a_f (u - v_s) = -eps_rate z (z from the base), leaves
// through the moving drained face, so p = (B / a_f^2) eps_rate (H^2 - z^2) / 2 (Darcy with
// k = mu a_f^2 / B). Checks the mesh flux at a moving drained face and the drag's S.
TEST(PisoCore, ColumnSqueezedThroughItsMovingDrainedFaceGivesTheParabolicPressure) {
  PisoOptions o;
  const double H0 = 0.1, af0 = 0.4, B = 1e9;
  o.faces[2][1] = {true, 0.0};
  o.max_acoustic_courant = 1e4;  // steady state wanted: big implicit steps
  StructuredMesh m({1, 1, 20}, Box{{0, 0, 0}, {0.01, 0.01, H0}});
  const std::size_t N = m.cells();
  SolidCells s = uniform_solids(N, af0, B);
  std::vector<double> Vs(N);
  for (std::size_t c = 0; c < N; ++c) Vs[c] = (1 - af0) * m.volumes()[c];
  PisoCore core(o);
  core.initialise(m, s, 0.0);
  const double Td = H0 * H0 * B / (af0 * o.rho0 / o.C_f), dt = Td / 50;
  const double v_top = 1e-4 * H0 / (5 * Td);  // 1e-4 strain over 5 T_d
  FluidCells out;
  for (int k = 1; k <= 250; ++k) {
    std::vector<double> before(m.centres(2));
    m.move_to(Box{{0, 0, 0}, {0.01, 0.01, H0 - v_top * dt * k}});
    for (std::size_t c = 0; c < N; ++c) {
      s.af_old[c] = s.af[c];
      s.af[c] = 1 - Vs[c] / m.volumes()[c];
      s.vs[2][c] = (m.centres(2)[c] - before[c]) / dt;
      s.S[2][c] = B * s.vs[2][c];
    }
    core.advance(m, s, dt, out);
  }
  const double H = m.box().hi[2], rate = v_top / H, af = s.af[0];
  const double p_base = B / (af * af) * rate * H * H / 2;
  double worst = 0;
  for (std::size_t c = 0; c < N; ++c) {
    const double z = m.centres(2)[c];
    worst = std::max(worst, std::abs(out.p[c] - B / (af * af) * rate * (H * H - z * z) / 2) / p_base);
  }
  std::printf("squeezed column: p(base) = %.6g Pa, worst cell error %.3g of it, wall_p(base) %.6g Pa\n", p_base,
              worst, out.wall_p[2][0]);
  // Measured 1.3e-4 of p(base). 1e-3 allows for the half-cell difference at the drained face
  // (one-sided, first order for a quadratic profile), a_f and H changing by 1e-4 during the
  // run and the start-up transient (e^(-pi^2/4 * 5) = 4e-6).
  EXPECT_LT(worst, 1e-3);
  // The base's pressure is extrapolated from the cell with its Gauss gradient, whose sealed
  // face (zero gradient) halves it: measured 7.4e-4 high; 2e-3.
  EXPECT_NEAR(out.wall_p[2][0], p_base, 2e-3 * p_base);
  EXPECT_EQ(out.wall_p[2][1], 0.0);
}

// ---- d. Terzaghi consolidation (fixed skeleton) ----------------------------------------------
// One-dimensional, drained at the top (zeta = 0 is the drained face, zeta = H the sealed
// base): p / p0 = sum_m 2 / M sin(M zeta / H) exp(-M^2 T), M = pi (2 m + 1) / 2, T = c_v t / H^2;
// U = 1 - sum_m 2 / M^2 exp(-M^2 T).
using test::terzaghi_p;  // terzaghi.hpp
using test::terzaghi_U;

struct TerzaghiError {
  double p = 0, U = 0;
};

// Column along z of n cells; c_v dt / h^2 = 0.5 so the time error (O(dt)) falls with h^2 too.
TerzaghiError terzaghi(int n) {
  PisoOptions o;
  const double H = 0.1, af = 0.4, B = 9e9, p0 = 1e5;
  o.faces[2][1] = {true, 0.0};
  o.max_acoustic_courant = 1e3;  // inertia-free regime: acoustic resolution not needed
  StructuredMesh m({1, 1, n}, Box{{0, 0, 0}, {0.01, 0.01, H}});
  const SolidCells s = uniform_solids(m.cells(), af, B);
  const double cv = af * (o.rho0 / o.C_f) / B, Td = H * H / cv;
  // The regime: inertial relaxation rho a_f / B = 4.4e-8 s and the transit H / c = 6.6e-5 s
  // against T_d = 0.099 s.
  EXPECT_LT(o.rho0 * af / B, 1e-5 * Td);
  EXPECT_LT(H * std::sqrt(o.C_f), 1e-3 * Td);
  PisoCore core(o);
  core.initialise(m, s, p0);
  const double h = H / n, dt = 0.5 * h * h / cv;
  FluidCells out;
  TerzaghiError e;
  double t = 0;
  for (double T : {0.05, 0.2, 0.5}) {
    const int steps = int(std::lround((T * Td - t) / dt));
    for (int k = 0; k < steps; ++k) core.advance(m, s, dt, out), t += dt;
    const double Tnow = t / Td;
    double mean = 0;
    for (int k = 0; k < n; ++k) {
      const double zeta = (H - m.centres(2)[k]) / H;
      e.p = std::max(e.p, std::abs(out.p[k] / p0 - terzaghi_p(zeta, Tnow)));
      mean += out.p[k] / p0 / n;
    }
    e.U = std::max(e.U, std::abs(1 - mean - terzaghi_U(Tnow)));
  }
  return e;
}

TEST(PisoCore, TerzaghiConsolidationConvergesToTheSeriesSolution) {
  const TerzaghiError e10 = terzaghi(10), e20 = terzaghi(20), e40 = terzaghi(40);
  const double order_p = std::log2(e20.p / e40.p), order_U = std::log2(e20.U / e40.U);
  std::printf("terzaghi: max |p - exact| / p0 = %.3g, %.3g, %.3g (n = 10, 20, 40), order %.2g; "
              "max |U - exact| = %.3g, %.3g, %.3g, order %.2g\n", e10.p, e20.p, e40.p, order_p,
              e10.U, e20.U, e40.U, order_U);
  // Second order in space with c_v dt / h^2 fixed (implicit Euler's O(dt) = O(h^2)): the
  // errors must fall monotonically, at an observed order above 1.5, and be small on 40 cells.
  EXPECT_LT(e20.p, e10.p);
  EXPECT_LT(e40.p, e20.p);
  EXPECT_GT(order_p, 1.5);
  EXPECT_GT(order_U, 1.5);
  EXPECT_LT(e40.p, 5e-3);
  EXPECT_LT(e40.U, 5e-3);
}

// ---- e. Guards -------------------------------------------------------------------------------
TEST(PisoCore, TimeStepAboveTheAcousticLimitThrowsNamingIt) {
  PisoOptions o;
  o.who = "/stages/0/fluid";
  StructuredMesh m({10, 1, 1}, Box{{0, 0, 0}, {0.1, 0.01, 0.01}});
  const SolidCells s = uniform_solids(m.cells(), 0.4, 0.0);
  PisoCore core(o);
  core.initialise(m, s, 0.0);
  const double lim = core.max_time_step(m);
  EXPECT_NEAR(lim, o.max_acoustic_courant * 0.01 * std::sqrt(o.C_f), 1e-15);  // 2 h / c at u = 0
  FluidCells out;
  EXPECT_NO_THROW(core.advance(m, s, lim, out));
  const std::string msg = error_of([&] { core.advance(m, s, 1.25 * lim, out); });
  std::printf("guard: %s\n", msg.c_str());
  EXPECT_NE(msg.find("/stages/0/fluid: "), std::string::npos);
  EXPECT_NE(msg.find("acoustic limit"), std::string::npos);
  EXPECT_NE(msg.find("every: {steps: N}"), std::string::npos);
  EXPECT_NE(msg.find("max_acoustic_courant"), std::string::npos);
  // Swept volumes that describe more than the interval since the last step.
  m.move_to(Box{{0, 0, 0}, {0.0999, 0.01, 0.01}});
  m.move_to(Box{{0, 0, 0}, {0.0998, 0.01, 0.01}});
  EXPECT_NE(error_of([&] { core.advance(m, s, lim / 2, out); }).find("move the mesh exactly once per advance"),
            std::string::npos);
}

TEST(PisoCore, FluidFractionOutOfRangeThrows) {
  StructuredMesh m({4, 4, 4}, Box{{0, 0, 0}, {0.01, 0.01, 0.01}});
  PisoCore core(PisoOptions{});
  SolidCells s = uniform_solids(m.cells(), 0.4, 0.0);
  core.initialise(m, s, 0.0);
  FluidCells out;
  for (double bad : {1.2, 0.0, -0.1, std::nan("")}) {
    SolidCells t = s;
    t.af[17] = bad;
    const std::string msg = error_of([&] { core.advance(m, t, 1e-7, out); });
    EXPECT_NE(msg.find("outside (0, 1]"), std::string::npos) << bad;
  }
  SolidCells t = s;
  t.af_old[3] = 1.5;
  EXPECT_NE(error_of([&] { core.advance(m, t, 1e-7, out); }).find("af_old"), std::string::npos);
}

TEST(PisoCore, NonFiniteInputsAndStatesThrow) {
  StructuredMesh m({4, 4, 4}, Box{{0, 0, 0}, {0.01, 0.01, 0.01}});
  PisoCore core(PisoOptions{});
  const SolidCells s = uniform_solids(m.cells(), 0.4, 1e6);
  core.initialise(m, s, 0.0);
  FluidCells out;
  SolidCells t = s;
  t.S[1][5] = std::nan("");
  EXPECT_NE(error_of([&] { core.advance(m, t, 1e-7, out); }).find("S_y"), std::string::npos);
  t = s;
  t.B[2] = std::numeric_limits<double>::infinity();
  EXPECT_NE(error_of([&] { core.advance(m, t, 1e-7, out); }).find("B = inf"), std::string::npos);
  // A density <= 0 (Eq. 18 past cavitation) at the start.
  PisoCore other(PisoOptions{});
  EXPECT_NE(error_of([&] { other.initialise(m, s, -1.01 * 1000 / 4.4e-7); }).find("density"), std::string::npos);
  // A solve that cannot reach its tolerance.
  PisoOptions tight;
  tight.max_iterations = 1;
  tight.max_acoustic_courant = 100;
  PisoCore stiff(tight);
  std::vector<double> p0(m.cells(), 0.0);
  p0[0] = 1e5;
  stiff.initialise(m, s, p0);
  const std::string msg = error_of([&] { stiff.advance(m, s, 50 * 0.0025 * std::sqrt(4.4e-7), out); });
  std::printf("guard: %s\n", msg.c_str());
  EXPECT_NE(msg.find("did not reach"), std::string::npos);
  // The failed step left the state as it was.
  EXPECT_EQ(stiff.pressure(), p0);
  for (int d = 0; d < 3; ++d)
    for (double v : stiff.velocity()[d]) EXPECT_EQ(v, 0.0);
}

TEST(PisoCore, OptionsOutOfRangeAreInputErrors) {
  auto refused = [](auto change) {
    PisoOptions o;
    o.who = "/fluid";
    change(o);
    try {
      PisoCore core(o);
    } catch (const InputError& e) {
      return std::string(e.what()).rfind("/fluid: ", 0) == 0;
    }
    return false;
  };
  EXPECT_TRUE(refused([](PisoOptions& o) { o.C_f = 0; }));
  EXPECT_TRUE(refused([](PisoOptions& o) { o.rho0 = -1; }));
  EXPECT_TRUE(refused([](PisoOptions& o) { o.correctors = 0; }));
  EXPECT_TRUE(refused([](PisoOptions& o) { o.max_acoustic_courant = 0; }));
  EXPECT_FALSE(refused([](PisoOptions&) {}));
}

// ---- f. save / load ----------------------------------------------------------------------------
// A 3D case with everything on: a moving mesh, a drained face, non-uniform a_f changing in
// time, drag and an explicit exchange.
struct Scene {
  StructuredMesh m{{6, 5, 4}, Box{{0, 0, 0}, {0.012, 0.01, 0.008}}};
  SolidCells s;
  PisoOptions o;
  Scene() {
    o.faces[2][1] = {true, 2e4};
    s = uniform_solids(m.cells(), 0.4, 0.0);
    for (std::size_t c = 0; c < m.cells(); ++c) {
      s.af[c] = s.af_old[c] = 0.38 + 0.04 * double(c % 5) / 4;
      s.B[c] = 1e6 * (1 + double(c % 3));
      s.S[0][c] = 1e3 * double(c % 4);
      s.S[2][c] = -2e3;
    }
  }
  void step(int k) {  // the box shrinks on x and z; a_f follows a fixed solid volume
    const double d = 1e-7 * k;
    std::vector<double> Vs(m.cells());
    for (std::size_t c = 0; c < m.cells(); ++c) Vs[c] = (1 - s.af[c]) * m.volumes()[c];
    m.move_to(Box{{d, 0, 0}, {0.012 - d, 0.01, 0.008 - d}});
    for (std::size_t c = 0; c < m.cells(); ++c) s.af_old[c] = s.af[c], s.af[c] = 1 - Vs[c] / m.volumes()[c];
  }
};

TEST(PisoCore, SaveLoadIsBitIdentical) {
  const double dt = 1e-6;
  Scene a, b;
  PisoCore ref(a.o), first(b.o);
  ref.initialise(a.m, a.s, 0.0);
  first.initialise(b.m, b.s, 0.0);
  FluidCells ra, rb;
  for (int k = 1; k <= 5; ++k) a.step(k), ref.advance(a.m, a.s, dt, ra), b.step(k), first.advance(b.m, b.s, dt, rb);
  // Through CBOR, as the checkpoint stores it (framework/src/scheduler/checkpoint.cpp).
  const json saved = json::from_cbor(json::to_cbor(first.save()));
  PisoCore second(b.o);
  second.load(saved);
  for (int k = 6; k <= 10; ++k) a.step(k), ref.advance(a.m, a.s, dt, ra), b.step(k), second.advance(b.m, b.s, dt, rb);
  EXPECT_GT(std::abs(ra.u[2][0]), 0.0);  // something flows
  for (std::size_t c = 0; c < a.m.cells(); ++c) {
    ASSERT_EQ(ra.p[c], rb.p[c]) << c;
    for (int d = 0; d < 3; ++d) ASSERT_EQ(ra.u[d][c], rb.u[d][c]) << c;
  }
  EXPECT_EQ(ref.fluid_mass(), second.fluid_mass());
  for (int a2 = 0; a2 < 3; ++a2)
    for (int side = 0; side < 2; ++side) EXPECT_EQ(ra.wall_p[a2][side], rb.wall_p[a2][side]);
}

// The core has no parallel region and Eigen's column-major sparse products are serial, but
// the library is built with OpenMP (through grainlab_core): two threads must change no bit.
TEST(PisoCore, ResultsDoNotDependOnTheThreadCount) {
  auto run = [](int threads) {
    omp_set_num_threads(threads);
    Scene a;
    PisoCore core(a.o);
    core.initialise(a.m, a.s, 0.0);
    FluidCells out;
    for (int k = 1; k <= 5; ++k) a.step(k), core.advance(a.m, a.s, 1e-6, out);
    return out.p;
  };
  const auto one = run(1), two = run(2);
  omp_set_num_threads(1);
  EXPECT_EQ(one, two);
}

// ---- Performance: the paper's 16^3 mesh ---------------------------------------------------------
TEST(PisoCore, SixteenCubedStepCost) {
  PisoOptions o;
  o.faces[2][1] = {true, 0.0};
  const double L = 0.0375;  // 16 cells of 2.34 mm, the paper's mesh
  StructuredMesh m({16, 16, 16}, Box{{0, 0, 0}, {L, L, L}});
  SolidCells s = uniform_solids(m.cells(), 0.4, 0.0);
  for (std::size_t c = 0; c < m.cells(); ++c) {
    s.af[c] = s.af_old[c] = 0.36 + 0.08 * double((c * 7919) % 13) / 12;
    s.B[c] = 5e6;
    s.S[2][c] = 1e4;
  }
  PisoCore core(o);
  core.initialise(m, s, 1e5);
  FluidCells out;
  const double dt = 0.5 * core.max_time_step(m);
  const int steps = 20;
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 1; k <= steps; ++k) {
    const double d = 1e-8 * k;
    m.move_to(Box{{0, 0, d}, {L, L, L - d}});
    core.advance(m, s, dt, out);
  }
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() / steps;
  const auto& st = core.stats();
  std::printf("16^3: %.3g ms/step; momentum %d iterations, pressure %d + %d, continuity error %.3g\n", ms,
              st.momentum_iterations, st.pressure_iterations.at(0), st.pressure_iterations.at(1),
              st.continuity_error);
  ASSERT_EQ(st.pressure_iterations.size(), 2u);
  EXPECT_LE(st.pressure_residual.at(1), o.pressure_tolerance);
  // Target a few ms; 50 ms leaves room for the shared two-core machine and catches a
  // rebuilt-every-step or dense-solve regression (~10x).
  EXPECT_LT(ms, 50.0);
}

}  // namespace
