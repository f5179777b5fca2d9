// Pair coefficients (/material_pairs) and rigid wall materials, through the contact plugins
// and the engine as an experiment runs them.
#include <cmath>
#include <cstdio>

#include "contact_fixture.hpp"

namespace {

constexpr double R = 1e-3, rho = 2500, v = 0.5;
const ct::json kSand = {{"E", 1e8}, {"nu", 0.3}, {"restitution", 0.9}, {"mu_s", 0.5}};
const ct::json kSteel = {{"E", 2e8}, {"nu", 0.25}, {"restitution", 0.9}, {"mu_s", 0.5}};

grainlab::MaterialPair pair(std::size_t a, std::size_t b, ct::json props) {
  grainlab::MaterialPair p;
  p.a = a;
  p.b = b;
  p.props = std::move(props);
  p.pointer = "/material_pairs/0";
  return p;
}

// A sphere falling on a floor at v; its rebound ratio.
double rebound_on_floor(ct::Scene& sc, std::uint16_t sphere_mat, std::uint16_t floor_mat, double E_floor_star) {
  sc.sphere(1, {0, 0, R + 1e-6}, R, rho, sphere_mat, {0, 0, -v});
  sc.wall("floor", {0, 0, 1}, 0.0, floor_mat);
  sc.add_model("contact/hertz_mindlin");
  const auto h = ct::hertz_impact(ct::sphere_mass(R, rho), R, E_floor_star, v);
  sc.start(h.t_c / 2000);
  auto& P = sc.s.particles;
  const auto c = ct::collide(sc, [&] { return R - P.z[0]; }, [&] { return 0.0; }, 20000);
  EXPECT_TRUE(c.ended);
  return P.vz[0] / v;
}

// A pair value replaces the geometric mean for that pair only: sand on a steel floor with
// the pair's e = 0.3 rebounds at 0.3, two sand spheres (no pair entry) at 0.9. 2e-3: the
// Verlet error at 2000 steps per contact (test_contact_restitution).
TEST(MaterialPairs, PairRestitutionReplacesTheMeanForThatPairOnly) {
  const double es = ct::e_star(1e8, 0.3, 2e8, 0.25);
  {
    ct::Scene sc;
    const auto sand = sc.material("sand", kSand), steel = sc.material("steel", kSteel);
    sc.s.materials.pairs.push_back(pair(steel, sand, {{"restitution", 0.3}}));  // either order
    const double e = rebound_on_floor(sc, sand, steel, es);
    std::printf("sand on steel, pair e 0.3: %.5f\n", e);
    EXPECT_NEAR(e, 0.3, 2e-3);
  }
  {
    ct::Scene sc;
    const auto sand = sc.material("sand", kSand), steel = sc.material("steel", kSteel);
    sc.s.materials.pairs.push_back(pair(steel, sand, {{"restitution", 0.3}}));
    const double e = rebound_on_floor(sc, sand, sand, ct::e_star(1e8, 0.3, 1e8, 0.3));
    std::printf("sand on sand, no pair entry: %.5f\n", e);
    EXPECT_NEAR(e, 0.9, 2e-3);
  }
}

// The pair's mu_s is the Coulomb limit of that pair: a sliding impact of sand on steel
// (both mu_s 0.5, the pair 0.1, e = 1) carries J_t = 0.1 J_n (2e-3 as in
// test_contact_oblique: only the first step departs from the limit). An out-of-range pair
// value names its pointer.
TEST(MaterialPairs, PairFrictionIsTheCoulombLimitAndRangeErrorsNameThePair) {
  ct::Scene sc;
  const auto sand = sc.material("sand", kSand), steel = sc.material("steel", kSteel);
  sc.s.materials.pairs.push_back(pair(sand, steel, {{"mu_s", 0.1}, {"restitution", 1.0}}));
  const double mu = 0.1, vn = v, vt = 2 * 3.5 * mu * 2 * vn;  // twice the sliding threshold
  sc.sphere(1, {0, 0, R + 1e-6}, R, rho, sand, {vt, 0, -vn});
  sc.wall("floor", {0, 0, 1}, 0.0, steel);
  sc.add_model("contact/hertz_mindlin", {{"limit_force", true}});
  const double m = ct::sphere_mass(R, rho);
  sc.start(ct::hertz_impact(m, R, ct::e_star(1e8, 0.3, 2e8, 0.25), vn).t_c / 2000);
  auto& P = sc.s.particles;
  EXPECT_TRUE(ct::collide(sc, [&] { return R - P.z[0]; }, [&] { return 0.0; }, 20000).ended);
  const double jn = m * (P.vz[0] + vn), jt = m * (vt - P.vx[0]);
  std::printf("sand on steel, pair mu_s 0.1: J_t/J_n %.5f\n", jt / jn);
  EXPECT_NEAR(jt / jn / mu, 1.0, 2e-3);

  sc.s.materials.pairs[0].props["mu_s"] = -0.1;
  try {
    sc.models[0].m->materials_changed(sc.s.materials, sc.s.walls);
    ADD_FAILURE() << "a negative pair mu_s was accepted";
  } catch (const grainlab::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/material_pairs/0/mu_s: -0.1 is outside [0, inf)"), std::string::npos)
        << e.what();
  }
}

// A rigid floor: E* is the sphere's alone, E/(1 - nu^2). The elastic impact matches Hertz's
// closed form (1e-4: the duration is interpolated between steps, 2000 per contact; measured
// 1.2e-7) and equals the limit of an ever stiffer floor: against E = 1e20 Pa, whose
// compliance is 1e-12 of the sphere's, the rebound, duration and peak overlap agree to 1e-9.
TEST(RigidWall, ImpactOnARigidFloorIsTheStiffLimit) {
  auto run = [](ct::json floor, ct::Collision& c) {
    ct::Scene sc;
    ct::json elastic = kSand;
    elastic["restitution"] = 1.0;  // an elastic impact: Hertz's closed form
    const auto sand = sc.material("sand", elastic);
    const auto wall = sc.material("floor", std::move(floor));
    sc.sphere(1, {0, 0, R + 1e-6}, R, rho, sand, {0, 0, -v});
    sc.wall("floor", {0, 0, 1}, 0.0, wall);
    sc.add_model("contact/hertz_mindlin");
    const auto h = ct::hertz_impact(ct::sphere_mass(R, rho), R, 1e8 / (1 - 0.09), v);
    sc.start(h.t_c / 2000);
    auto& P = sc.s.particles;
    c = ct::collide(sc, [&] { return R - P.z[0]; }, [&] { return 0.0; }, 20000);
    EXPECT_TRUE(c.ended);
    return std::pair{P.vz[0] / v, h};
  };
  ct::Collision rigid, stiff;
  const auto [e_rigid, h] = run({{"rigid", true}, {"restitution", 1.0}, {"mu_s", 0.5}}, rigid);
  const auto [e_stiff, h2] = run({{"E", 1e20}, {"nu", 0.3}, {"restitution", 1.0}, {"mu_s", 0.5}}, stiff);
  std::printf("rigid floor: t_c %.6e (Hertz %.6e), d_max %.6e (%.6e); E = 1e20: t_c %.6e, d_max %.6e\n", rigid.t_c,
              h.t_c, rigid.d_max, h.d_max, stiff.t_c, stiff.d_max);
  EXPECT_NEAR(rigid.t_c / h.t_c, 1.0, 1e-4);
  EXPECT_NEAR(rigid.d_max / h.d_max, 1.0, 1e-4);
  EXPECT_NEAR(e_rigid, 1.0, 1e-3);
  EXPECT_NEAR(rigid.t_c / stiff.t_c, 1.0, 1e-9);
  EXPECT_NEAR(rigid.d_max / stiff.d_max, 1.0, 1e-9);
  EXPECT_NEAR(e_rigid, e_stiff, 1e-9);
}

}  // namespace
