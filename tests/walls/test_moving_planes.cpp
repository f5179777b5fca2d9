// Planes moving at a prescribed velocity, against closed forms for one grain under gravity
// g on a floor with friction mu:
//  - a conveyor (in-plane velocity V): a grain that cannot turn slides at mu g until it has
//    the belt's speed, at t = V / (mu g), and rides along; a free solid sphere's contact
//    point catches up at (1 + 5/2) mu g, so it slides until t = 2 V / (7 mu g) and then
//    rolls at 2 V / 7 with spin 5 V / (7 r);
//  - a rising floor (velocity V along its normal) picks up a grain at rest and carries it
//    at V, on the overlap that carries its weight, through many neighbour-list rebuilds.
// Measured errors are printed ([ measured ]); the tolerances say why they are what they are.
#include <gtest/gtest.h>

#include <cmath>

#include "walls_fixture.hpp"

using namespace grainlab;
using namespace grainlab::test;

namespace {

constexpr double r = 1e-3, g = 9.81, mu = 0.4, V = 0.05, dt = 1e-6;

// A grain resting on a conveyor floor (z = 0 moving at V along x), on its weight's overlap.
GrainScene conveyor(bool lock) {
  GrainScene sc(mu);
  sc.s.gravity = {0, 0, -g};
  const double m = sphere_mass(r);
  sc.s.particles.add(1, 0, 0, r - rest_overlap(r, m * g), r, 2500.0, 0);
  if (lock) sc.lock_rotation(0);
  sc.s.walls.list.push_back(moving_plane({0, 0, 0}, {0, 0, 1}, {V, 0, 0}));
  sc.start(dt);
  return sc;
}

// The Coulomb limit holds from the first step (coulomb_cap total, walls_fixture.hpp), so
// the sliding grain follows v = mu g t to rounding; the step at which it sticks is known to
// velocity Verlet's step, two steps with the detection's.
constexpr double kStickTol = 2 * dt;

}  // namespace

TEST(MovingPlanes, AConveyorDragsAGrainThatCannotTurnToItsSpeedAtVOverMuG) {
  GrainScene sc = conveyor(true);
  const double t_star = V / (mu * g);
  double t_stick = -1, worst = 0;
  while (sc.s.time < 2 * t_star) {
    sc.step();
    const double t = sc.s.time, vx = sc.s.particles.vx[0];
    if (t < t_star - kStickTol) worst = std::max(worst, std::abs(vx - mu * g * t));
    if (t_stick < 0 && t > 0.5 * t_star && sc.friction_use(mu) < 1 - 1e-9) t_stick = t;
  }
  // sliding: v = mu g t (to rounding: 1e-9 V)
  EXPECT_LT(worst, 1e-9 * V) << "sliding phase: worst |v - mu g t| (m/s)";
  // it sticks when it has the belt's speed
  EXPECT_NEAR(t_stick, t_star, kStickTol) << "t* = V / (mu g) = " << t_star << " s";
  // then rides along: the belt's speed (the spring's release has died out: 1e-8), no spin,
  // no vertical motion
  EXPECT_NEAR(sc.s.particles.vx[0], V, 1e-8 * V);
  EXPECT_EQ(sc.s.particles.wy[0], 0.0);
  EXPECT_NEAR(sc.s.particles.vz[0], 0.0, 1e-6 * V);
  std::printf("[ measured ] sliding: max |v - mu g t| = %.3g m/s (bound %.3g); t_stick - V/(mu g) = %.3g s; "
              "riding: v/V - 1 = %.3g\n", worst, 1e-9 * V, t_stick - t_star, sc.s.particles.vx[0] / V - 1);
}

TEST(MovingPlanes, AConveyorSpinsUpAFreeSphereWhichRollsAtTwoSeventhsOfTheBeltSpeed) {
  GrainScene sc = conveyor(false);
  const double t_slip = 2 * V / (7 * mu * g);
  double t_stick = -1, worst = 0;
  while (sc.s.time < 3 * t_slip) {
    sc.step();
    const double t = sc.s.time, vx = sc.s.particles.vx[0];
    if (t < t_slip - kStickTol) worst = std::max(worst, std::abs(vx - mu * g * t));
    if (t_stick < 0 && t > 0.5 * t_slip && sc.friction_use(mu) < 1 - 1e-9) t_stick = t;
  }
  EXPECT_LT(worst, 1e-9 * V) << "sliding phase: worst |v - mu g t| (m/s)";
  EXPECT_NEAR(t_stick, t_slip, kStickTol) << "t_s = 2 V / (7 mu g) = " << t_slip << " s";
  // rolling on the belt: v = 2 V / 7, w_y = -5 V / (7 r), so the contact point has the belt's
  // speed (v - r w_y = V); whenever it sticks, the impulse J gives v = J / m, r w = 5/2 v
  // (the spring's release has died out: 1e-8)
  const double vx = sc.s.particles.vx[0], wy = sc.s.particles.wy[0];
  EXPECT_NEAR(vx, 2 * V / 7, 1e-8 * V);
  EXPECT_NEAR(wy, -5 * V / (7 * r), 1e-8 * V / r);
  EXPECT_NEAR(vx - r * wy, V, 1e-8 * V);
  std::printf("[ measured ] sliding: max |v - mu g t| = %.3g m/s; t_stick - 2V/(7 mu g) = %.3g s; "
              "rolling: v/(2V/7) - 1 = %.3g, w/(-5V/7r) - 1 = %.3g\n",
              worst, t_stick - t_slip, vx / (2 * V / 7) - 1, wy / (-5 * V / (7 * r)) - 1);
}

TEST(MovingPlanes, ARisingFloorPicksUpAGrainAndCarriesItAtItsSpeed) {
  GrainScene sc(mu);
  sc.s.gravity = {0, 0, -g};
  const double m = sphere_mass(r), d0 = rest_overlap(r, m * g);
  sc.s.particles.add(1, 0, 0, r - d0, r, 2500.0, 0);
  sc.s.walls.list.push_back(moving_plane({0, 0, 0}, {0, 0, 1}, {0, 0, V}));
  sc.start(dt);
  const auto builds0 = sc.engine->stats().rebuilds;
  while (sc.s.time < 0.1) sc.step();  // the floor rises 5 radii: the skin is 0.2 r
  const Wall& w = sc.s.walls.list[0];
  EXPECT_NEAR(w.point[2], V * sc.s.time, 1e-12);
  EXPECT_NEAR(w.offset, V * sc.s.time, 1e-12);
  // carried: the floor's speed, its weight on the floor, on the weight's overlap (the
  // bounces of the pick-up, e = 0.3, have died out long before 0.1 s: 1e-9, 1e-8 of d0)
  EXPECT_NEAR(sc.s.particles.vz[0], V, 1e-9 * V);
  EXPECT_NEAR(w.force[2], -m * g, 1e-9 * m * g);  // the force on the wall
  EXPECT_NEAR(sc.s.particles.z[0] - w.offset, r - d0, 1e-8 * d0);
  EXPECT_EQ(w.contacts, 1u);
  EXPECT_GT(sc.engine->stats().rebuilds - builds0, 40) << "the floor's travel triggers rebuilds";
  std::printf("[ measured ] v/V - 1 = %.3g, F_wall/(m g) + 1 = %.3g, (gap - (r - d0))/d0 = %.3g, rebuilds %lld\n",
              sc.s.particles.vz[0] / V - 1, w.force[2] / (m * g) + 1,
              (sc.s.particles.z[0] - w.offset - (r - d0)) / d0,
              static_cast<long long>(sc.engine->stats().rebuilds - builds0));
}
