// Restitution of a damped Hertz contact (sphere on a wall), both normal-force options.
// limit_force off (LIGGGHTS default): the rebound/impact speed ratio equals the input e
// (the damping gamma_n ~ d^(1/4) makes e speed-independent, and -2 sqrt(5/6) beta gives
// exactly e when the force may turn attractive; an RK4 solution agrees to 1e-8).
// limit_force on: the contact ends when F_n first reaches 0, before the overlap closes, so
// less energy is lost: the expected values come from an independent RK4 solution of the
// same ODE below (0.397, 0.550, 0.873, 0.951 for e = 0.3, 0.5, 0.87, 0.95).
#include <cmath>
#include <cstdio>

#include "contact_fixture.hpp"
#include "grainlab/contact/clipped_damping.hpp"
#include "grainlab/contact/pair_materials.hpp"

namespace {

constexpr double R = 1e-3, rho = 2500, v = 0.5;

// Nondimensional m x'' = -(x^1.5 + c x^0.25 x') (m = K = v0 = 1), c from e as in
// hertz_mindlin; returns the rebound speed. limit: force clipped at 0 and contact over
// once the clipped force vanishes while separating.
double rk4_restitution(double e, bool limit) {
  const double le = std::log(e), beta = le / std::sqrt(le * le + M_PI * M_PI);
  const double c = -2 * std::sqrt(5.0 / 6.0) * beta * std::sqrt(2 * 0.75);  // E* sqrt(R) = 0.75 K
  auto acc = [&](double x, double u) {
    if (x <= 0) return 0.0;
    double F = std::pow(x, 1.5) + c * std::pow(x, 0.25) * u;
    if (limit && F < 0) F = 0;
    return -F;
  };
  double x = 0, u = 1;
  const double h = 2e-5;
  for (long k = 1;; ++k) {
    const double k1x = u, k1u = acc(x, u);
    const double k2x = u + 0.5 * h * k1u, k2u = acc(x + 0.5 * h * k1x, u + 0.5 * h * k1u);
    const double k3x = u + 0.5 * h * k2u, k3u = acc(x + 0.5 * h * k2x, u + 0.5 * h * k2u);
    const double k4x = u + h * k3u, k4u = acc(x + h * k3x, u + h * k3u);
    x += h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
    u += h / 6 * (k1u + 2 * k2u + 2 * k3u + k4u);
    if (k > 5 && (x <= 0 || (limit && u < 0 && acc(x, u) == 0))) return -u;
  }
}

struct Impact {
  double rebound;  // vz / v at the end
  bool ended;      // the overlap closed (the sphere left the wall)
};

Impact impact(double e, bool limit, long steps = 20000, const char* calibration = "unclipped") {
  ct::Scene sc;
  const auto sand = sc.material(
      "sand", {{"E", 1e8}, {"nu", 0.3}, {"restitution", e}, {"mu_s", 0.0}});
  sc.sphere(1, {0, 0, R + 1e-6}, R, rho, sand, {0, 0, -v});
  sc.wall("floor", {0, 0, 1}, 0.0, sand);
  sc.add_model("contact/hertz_mindlin", {{"limit_force", limit}, {"damping_calibration", calibration}});
  const double m = ct::sphere_mass(R, rho);
  const auto h = ct::hertz_impact(m, R, ct::e_star(1e8, 0.3, 1e8, 0.3), v);
  sc.start(h.t_c / 2000);
  auto& P = sc.s.particles;
  const auto c = ct::collide(sc, [&] { return R - P.z[0]; }, [&] { return 0.0; }, steps);
  return {P.vz[0] / v, c.ended};
}

double achieved(double e, bool limit) {
  const Impact i = impact(e, limit);
  EXPECT_TRUE(i.ended);
  return i.rebound;
}

TEST(Restitution, AttractionAllowedGivesInputE) {
  for (double e : {0.3, 0.5, 0.87, 0.95}) {
    const double got = achieved(e, false);
    std::printf("limit_force off: e = %.2f achieved %.5f (RK4 %.5f)\n", e, got,
                rk4_restitution(e, false));
    // 2e-3: velocity Verlet with a velocity-dependent force at 2000 steps per contact
    EXPECT_NEAR(got, e, 2e-3) << "e = " << e;
  }
}

TEST(Restitution, ClippedForceGivesHigherE) {
  for (double e : {0.3, 0.5, 0.87, 0.95}) {
    const double got = achieved(e, true), ref = rk4_restitution(e, true);
    std::printf("limit_force on:  e = %.2f achieved %.5f (RK4 %.5f)\n", e, got, ref);
    EXPECT_GT(got, e) << "clipping must lose less energy, e = " << e;
    // 5e-4: below the smallest excess over e (0.0005 at e = 0.95), above the time-step
    // error (~1e-4 at 2000 steps per contact)
    EXPECT_NEAR(got, ref, 5e-4) << "e = " << e;
  }
  const double half = achieved(0.5, true);  // docs/paper.md: about 0.55 for e = 0.5
  EXPECT_GT(half, 0.54);
  EXPECT_LT(half, 0.56);
}

// e = 0, perfectly plastic: the damping takes its limit beta = -1 (ln e -> -infinity). With
// attraction allowed the damping law's e is exact, so the sphere must not leave the wall:
// after 10 contact times it still touches it and moves at under 1e-3 of its impact speed
// (measured 4.8e-5). e = 1e-6 (beta = -0.975) is the same within the 2e-3 of velocity
// Verlet at 2000 steps per contact: the range is continuous at its end.
TEST(Restitution, ZeroIsThePerfectlyPlasticLimit) {
  const Impact zero = impact(0.0, false);
  std::printf("e = 0: contact ended %d, vz / v = %.3g after 10 contact times\n", zero.ended, zero.rebound);
  EXPECT_FALSE(zero.ended);
  EXPECT_LT(std::abs(zero.rebound), 1e-3);
  const Impact tiny = impact(1e-6, false);
  std::printf("e = 1e-6: contact ended %d, rebound %.3g\n", tiny.ended, tiny.rebound);
  EXPECT_LT(std::abs(tiny.rebound), 2e-3);
}

// The clipped calibration (damping_calibration: "clipped", clipped_damping.hpp): with the
// force clipped at 0, the damping is solved so that the impact rebounds at exactly e.
// 5e-4: the velocity-Verlet error at 2000 steps per contact, as above (measured <= 1.4e-4).
TEST(Restitution, ClippedCalibrationReboundsAtTheInputE) {
  for (double e : {0.1, 0.3, 0.5, 0.87, 0.95}) {
    const Impact i = impact(e, true, 20000, "clipped");
    std::printf("limit_force on, clipped calibration: e = %.2f achieved %.5f\n", e, i.rebound);
    EXPECT_TRUE(i.ended);
    EXPECT_NEAR(i.rebound, e, 5e-4) << "e = " << e;
  }
}

// The calibration's Hertz solver against an independent closed form: Schwager and
// Poeschel's rebound of the clipped linear dashpot, e = exp(-zeta w0 t_c). The clipped
// Hertz rebound with damping beta equals the clipped linear one with zeta = -beta (as the
// unclipped ones both equal the input e): measured to 2e-7 over e = 0.01-0.999, the RK4's
// own error at h = 1e-4 (halving h moves it by 1.4e-7). 1e-6 leaves room for that.
TEST(Restitution, ClippedHertzReboundIsTheLinearClosedForm) {
  using namespace grainlab::contact;
  for (double e : {0.01, 0.1, 0.3, 0.5, 0.87, 0.95, 0.999}) {
    const double beta = restitution_beta(e);
    const double hertz = hertz_clipped_restitution(beta), closed = linear_clipped_restitution(-beta);
    std::printf("e %.3f: clipped Hertz %.8f, linear closed form %.8f\n", e, hertz, closed);
    EXPECT_NEAR(hertz, closed, 1e-6);
    EXPECT_NEAR(hertz_clipped_restitution(beta, 5e-5), hertz, 1e-6);  // converged in h
    EXPECT_NEAR(hertz_clipped_restitution(hertz_clipped_beta(e, "test")), e, 1e-9);
  }
  // the closed form's branches meet: zeta = 1 is e^-2, continuous from both sides
  EXPECT_NEAR(linear_clipped_restitution(1 - 1e-9), std::exp(-2.0), 1e-7);
  EXPECT_NEAR(linear_clipped_restitution(1 + 1e-9), std::exp(-2.0), 1e-7);
  EXPECT_THROW(hertz_clipped_beta(0.0, "test"), grainlab::InputError);  // e = 0 unreachable
}

// contact/linear_spring_dashpot on a wall, force clipped: the DEM rebound follows the closed
// form with the usual damping, and equals e with the clipped calibration. 1e-3: velocity
// Verlet with a dashpot at 2000 steps per contact (first order in dt: 3e-3 at 200 steps).
TEST(Restitution, LinearClippedImpactFollowsTheClosedForm) {
  using namespace grainlab::contact;
  const double kn = 1e4, m = ct::sphere_mass(R, rho), tc = M_PI * std::sqrt(m / kn);
  for (const char* calibration : {"unclipped", "clipped"})
    for (double e : {0.1, 0.3, 0.5, 0.9}) {
      ct::Scene sc;
      const auto sand = sc.material("sand", {{"restitution", e}, {"mu_s", 0.0}});
      sc.sphere(1, {0, 0, R + 1e-6}, R, rho, sand, {0, 0, -v});
      sc.wall("floor", {0, 0, 1}, 0.0, sand);
      sc.add_model("contact/linear_spring_dashpot",
                   {{"kn", kn}, {"limit_force", true}, {"damping_calibration", calibration}});
      sc.start(tc / 2000);
      auto& P = sc.s.particles;
      const auto c = ct::collide(sc, [&] { return R - P.z[0]; }, [&] { return 0.0; }, 20000);
      EXPECT_TRUE(c.ended);
      const double expect = std::string(calibration) == "clipped" ? e : linear_clipped_restitution(-restitution_beta(e));
      std::printf("linear, clipped force, %s: e = %.2f achieved %.5f, expected %.5f\n", calibration, e,
                  P.vz[0] / v, expect);
      EXPECT_NEAR(P.vz[0] / v, expect, 1e-3) << calibration << " e = " << e;
    }
}

TEST(Restitution, ClippedCalibrationNeedsTheClippedForce) {
  ct::Scene sc;
  sc.material("sand", {{"E", 1e8}, {"nu", 0.3}, {"restitution", 0.5}, {"mu_s", 0.0}});
  EXPECT_THROW(sc.add_model("contact/hertz_mindlin", {{"damping_calibration", "clipped"}}), grainlab::InputError);
  EXPECT_THROW(sc.add_model("contact/linear_spring_dashpot", {{"kn", 1e4}, {"damping_calibration", "clipped"}}),
               grainlab::InputError);
}

}  // namespace
