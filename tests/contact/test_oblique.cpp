// Oblique impact of a sphere on a flat wall (Maw-Barber-Fawcett / Chung-Ooi 2011 test 6
// type). Rigid-body impulse theory: with J_n = m (1+e) v_n and a friction impulse capped at
// mu J_n, the contact point keeps sliding through the whole impact when
// v_t >= 3.5 mu (1+e) v_n (the 3.5 = 1 + m R^2 / I); then J_t = mu J_n exactly and the
// rebound spin is w = R J_t / I = 5 mu (1+e) v_n / (2 R). Below that, the tangential
// spring sticks for part of the impact and J_t < mu J_n.
#include <cmath>
#include <cstdio>
#include <utility>

#include "contact_fixture.hpp"

namespace {

constexpr double R = 1e-3, rho = 2500, vn = 0.5, mu = 0.3;

struct Rebound {
  double e, jt_over_jn, w, vt_contact_after;
};

// e_in = 1 (no damping) or damped with limit_force on: F_n >= 0 throughout, so
// |F_t| = mu F_n while sliding integrates to J_t = mu J_n.
Rebound oblique(double vt, double e_in, const char* cap = "elastic", const char* calibration = "unclipped",
               bool limit = true) {
  ct::Scene sc;
  const auto sand = sc.material(
      "sand", {{"E", 1e8}, {"nu", 0.3}, {"restitution", e_in}, {"mu_s", mu}});
  sc.sphere(1, {0, 0, R + 1e-6}, R, rho, sand, {vt, 0, -vn});
  sc.wall("floor", {0, 0, 1}, 0.0, sand);
  sc.add_model("contact/hertz_mindlin",
               {{"limit_force", limit}, {"coulomb_cap", cap}, {"damping_calibration", calibration}});
  const double m = ct::sphere_mass(R, rho);
  const auto h = ct::hertz_impact(m, R, ct::e_star(1e8, 0.3, 1e8, 0.3), vn);
  sc.start(h.t_c / 2000);
  auto& P = sc.s.particles;
  const auto c = ct::collide(sc, [&] { return R - P.z[0]; }, [&] { return 0.0; }, 20000);
  EXPECT_TRUE(c.ended);
  Rebound r;
  r.e = P.vz[0] / vn;
  const double jn = m * (P.vz[0] + vn), jt = m * (vt - P.vx[0]);
  r.jt_over_jn = jt / jn;
  r.w = P.wy[0];  // sliding in +x: friction along -x at the bottom spins the sphere about +y
  r.vt_contact_after = P.vx[0] - R * P.wy[0];
  return r;
}

TEST(Oblique, GrossSlidingImpulseAndSpin) {
  // e = 1 (no dashpot) with LIGGGHTS' cap, and e = 0.5 with the cap on the total force:
  // both keep |F_t| = mu F_n while sliding
  for (auto [e_in, cap] : {std::pair{1.0, "elastic"}, std::pair{0.5, "total"}}) {
    const double vt = 2 * 3.5 * mu * (1 + e_in) * vn;  // twice the sliding threshold
    const auto r = oblique(vt, e_in, cap);
    const double w_expected = 5 * mu * (1 + r.e) * vn / (2 * R);
    std::printf("sliding, e_in %.2f, cap %s: e %.4f, J_t/J_n %.5f (mu %.2f), w %.3f vs %.3f rad/s\n",
                e_in, cap, r.e, r.jt_over_jn, mu, r.w, w_expected);
    // 2e-3: only the first step of contact departs from the Coulomb limit
    EXPECT_NEAR(r.jt_over_jn / mu, 1.0, 2e-3);
    EXPECT_NEAR(r.w / w_expected, 1.0, 2e-3);
    EXPECT_GT(r.vt_contact_after, 0);  // still sliding forward at separation
  }
}

TEST(Oblique, LiggghtsCapLetsTheDashpotExceedCoulomb) {
  // LIGGGHTS checks only the spring force against mu |F_n|; while the spring is below it
  // (the first steps of a contact, when F_n is mostly damping), -gamma_t v_t is added
  // unchecked. At 2x the sliding threshold this raises J_t / J_n above mu (by ~9 % here).
  // This pins the LIGGGHTS algorithm (the bench comparison needs it); coulomb_cap =
  // "total" is the variant without the excess (previous test).
  const double vt = 2 * 3.5 * mu * 1.5 * vn;
  const auto r = oblique(vt, 0.5, "elastic");
  std::printf("sliding, e_in 0.50, cap elastic: J_t/J_n %.5f (mu %.2f)\n", r.jt_over_jn, mu);
  EXPECT_GT(r.jt_over_jn, 1.02 * mu);
  EXPECT_LT(r.jt_over_jn, 1.3 * mu);
}

TEST(Oblique, SmallAnglesStickAndStayBelowCoulomb) {
  // v_t at 0.2 of the threshold: the tangential spring holds (microslip regime); the
  // friction impulse stays clearly below the Coulomb limit and the contact point leaves
  // with much less tangential speed than it came with (Maw et al.: it may even reverse).
  const double vt = 0.2 * 3.5 * mu * 2 * vn;
  const auto r = oblique(vt, 1.0);
  std::printf("sticking: J_t/J_n %.4f (mu %.2f), contact-point v_t %.4f -> %.4f m/s\n",
              r.jt_over_jn, mu, vt, r.vt_contact_after);
  EXPECT_LT(r.jt_over_jn, 0.9 * mu);
  EXPECT_GT(r.jt_over_jn, 0);
  EXPECT_LT(std::fabs(r.vt_contact_after), 0.5 * vt);
}

// What no LIGGGHTS setting gives: the input restitution AND the Coulomb limit. With the
// force clipped, the cap on the total force and the clipped calibration, a sliding impact
// rebounds at e (5e-4: the Verlet error at 2000 steps per contact) with J_t = mu J_n (2e-3,
// as above). With the usual calibration the same settings rebound at 0.550.
TEST(Oblique, ClippedCalibrationGivesTheInputEAndTheCoulombImpulse) {
  const double e_in = 0.5, vt = 2 * 3.5 * mu * (1 + e_in) * vn;
  const auto r = oblique(vt, e_in, "total", "clipped");
  std::printf("sliding, e_in 0.50, cap total, clipped calibration: e %.5f, J_t/J_n %.5f (mu %.2f)\n", r.e,
              r.jt_over_jn, mu);
  EXPECT_NEAR(r.e, e_in, 5e-4);
  EXPECT_NEAR(r.jt_over_jn / mu, 1.0, 2e-3);
  const auto usual = oblique(vt, e_in, "total");
  EXPECT_GT(usual.e, 0.54);
}

// The four settings of docs/contact-models.md's table, at e = 0.5 and twice the sliding
// threshold: only the last gives both the input e and J_t = mu J_n. The figures the docs
// quote are printed here; the assertions pin what each setting is documented to do.
TEST(Oblique, WhichSettingsGiveTheInputEAndTheCoulombImpulse) {
  const double e_in = 0.5, vt = 2 * 3.5 * mu * (1 + e_in) * vn;
  struct Row {
    const char* name;
    bool limit;
    const char* cap;
    const char* calibration;
  };
  const Row rows[] = {{"LIGGGHTS defaults", false, "elastic", "unclipped"},
                      {"limit_force", true, "elastic", "unclipped"},
                      {"limit_force + cap total", true, "total", "unclipped"},
                      {"limit_force + cap total + clipped", true, "total", "clipped"}};
  for (const Row& w : rows) {
    const auto r = oblique(vt, e_in, w.cap, w.calibration, w.limit);
    std::printf("%-36s e %.4f (input 0.5), J_t / (mu J_n) %.4f\n", w.name, r.e, r.jt_over_jn / mu);
    const bool coulomb = std::string(w.cap) == "total";
    if (coulomb) EXPECT_NEAR(r.jt_over_jn / mu, 1.0, 2e-3) << w.name;
    else EXPECT_GT(r.jt_over_jn / mu, 1.02) << w.name;
    const bool exact_e = !w.limit || std::string(w.calibration) == "clipped";
    if (exact_e) EXPECT_NEAR(r.e, e_in, 2e-3) << w.name;
    else EXPECT_GT(r.e, 0.54) << w.name;
  }
}

}  // namespace
