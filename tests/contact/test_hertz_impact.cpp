// Normal impact against the undamped Hertz solution (e = 1): two equal spheres, and a
// sphere on a wall of another material. Tolerance 1 % (the issue's); with ~2000 steps per
// contact the velocity-Verlet error is ~1e-4, so 1 % leaves room only for a wrong law
// (a wrong E*, R* or m* shifts these by 10 % or more).
#include <cmath>
#include <cstdio>

#include "contact_fixture.hpp"

namespace {

const ct::json kSand = {{"E", 1e8}, {"nu", 0.3}, {"restitution", 1.0}, {"mu_s", 0.0}};
const ct::json kSteel = {{"E", 2e8}, {"nu", 0.25}, {"restitution", 1.0}, {"mu_s", 0.0}};
constexpr double R = 1e-3, rho = 2500, v = 1.0;

TEST(HertzImpact, TwoEqualSpheresMatchHertz) {
  ct::Scene sc;
  const auto sand = sc.material("sand", kSand);
  const double gap = 2e-6;
  sc.sphere(1, {-R - gap / 2, 0, 0}, R, rho, sand, {v, 0, 0});
  sc.sphere(2, {R + gap / 2, 0, 0}, R, rho, sand, {-v, 0, 0});
  sc.add_model("contact/hertz_mindlin");
  const double m = ct::sphere_mass(R, rho);
  const auto h = ct::hertz_impact(m / 2, R / 2, ct::e_star(1e8, 0.3, 1e8, 0.3), 2 * v);
  sc.start(h.t_c / 2000);
  auto& P = sc.s.particles;
  auto ov = [&] { return 2 * R - (P.x[sc.at(2)] - P.x[sc.at(1)]); };
  auto f = [&] { return std::fabs(P.fx[sc.at(1)]); };
  const auto c = ct::collide(sc, ov, f, 10000);
  ASSERT_TRUE(c.ended);
  std::printf("t_c %.5e vs %.5e, d_max %.5e vs %.5e, F_max %.5e vs %.5e\n", c.t_c, h.t_c,
              c.d_max, h.d_max, c.f_max, h.f_max);
  EXPECT_NEAR(c.t_c / h.t_c, 1.0, 0.01) << "duration " << c.t_c << " vs " << h.t_c;
  EXPECT_NEAR(c.d_max / h.d_max, 1.0, 0.01) << "overlap " << c.d_max << " vs " << h.d_max;
  EXPECT_NEAR(c.f_max / h.f_max, 1.0, 0.01) << "force " << c.f_max << " vs " << h.f_max;
  // e = 1: elastic rebound (1e-3: the Verlet energy error at this resolution is ~1e-6)
  EXPECT_NEAR(P.vx[sc.at(1)], -v, 1e-3 * v);
  EXPECT_NEAR(P.vx[sc.at(2)], v, 1e-3 * v);
}

TEST(HertzImpact, SphereOnWallUsesWallMaterial) {
  ct::Scene sc;
  const auto sand = sc.material("sand", kSand);
  const auto steel = sc.material("steel", kSteel);
  const double gap = 2e-6;
  sc.sphere(1, {0, 0, R + gap}, R, rho, sand, {0, 0, -v});
  sc.wall("floor", {0, 0, 1}, 0.0, steel);
  sc.add_model("contact/hertz_mindlin");
  const double m = ct::sphere_mass(R, rho);
  // wall: R* = R_i, m* = m_i, E* from the sphere's and the wall's E, nu
  const auto h = ct::hertz_impact(m, R, ct::e_star(1e8, 0.3, 2e8, 0.25), v);
  sc.start(h.t_c / 2000);
  auto& P = sc.s.particles;
  auto ov = [&] { return R - P.z[0]; };
  auto f = [&] { return std::fabs(P.fz[0]); };
  const auto c = ct::collide(sc, ov, f, 10000);
  ASSERT_TRUE(c.ended);
  std::printf("t_c %.5e vs %.5e, d_max %.5e vs %.5e, F_max %.5e vs %.5e\n", c.t_c, h.t_c,
              c.d_max, h.d_max, c.f_max, h.f_max);
  EXPECT_NEAR(c.t_c / h.t_c, 1.0, 0.01) << "duration " << c.t_c << " vs " << h.t_c;
  EXPECT_NEAR(c.d_max / h.d_max, 1.0, 0.01) << "overlap " << c.d_max << " vs " << h.d_max;
  EXPECT_NEAR(c.f_max / h.f_max, 1.0, 0.01) << "force " << c.f_max << " vs " << h.f_max;
  EXPECT_NEAR(P.vz[0], v, 1e-3 * v);
  // after separation the wall carries no force (no stale contact left behind)
  EXPECT_NEAR(sc.s.walls.list[0].force[2], 0.0, 1e-12);
}

}  // namespace
