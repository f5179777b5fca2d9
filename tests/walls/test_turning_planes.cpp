// Planes turning about their point at a prescribed angular velocity w:
//  - the normal follows n(t) = R(w t) n0 (Rodrigues each step, renormalised);
//  - a tilting floor (turning about a horizontal axis through the grain's contact point)
//    holds a grain that turns with it (a block: its rotation is held at w) until the tilt
//    reaches the friction angle: tan(theta) = mu, with the normal force reduced by the
//    centripetal term m w^2 rho of the grain's centre (rho from the axis);
//  - the far part of a turning plane sweeps fast: the neighbour list must see it coming, or
//    a grain far from the axis is passed through.
#include <gtest/gtest.h>

#include <cmath>

#include "walls_fixture.hpp"

using namespace grainlab;
using namespace grainlab::test;

namespace {
constexpr double r = 1e-3, g = 9.81;
}

TEST(TurningPlanes, ATiltingFloorHoldsAGrainUntilTheFrictionAngle) {
  const double mu = 0.3, W = 0.5, dt = 1e-5;  // W: tilt rate (rad/s)
  GrainScene sc(mu);
  sc.s.gravity = {0, 0, -g};
  const double m = sphere_mass(r), d0 = rest_overlap(r, m * g), rho = r - d0;
  // the floor turns about the x axis through the contact point; the grain turns with it:
  // its centre moves at W x (rho n0) = -W rho y, and its spin is W rho / r, not W, because
  // the contact kernels take the contact point r (not rho) from the centre
  // (contact_batch.hpp): so its contact point moves with the floor's, which is at rest
  sc.s.particles.add(1, 0, 0, rho, r, 2500.0, 0, 0, -W * rho, 0, W * rho / r, 0, 0);
  sc.lock_rotation(0);
  sc.s.walls.list.push_back(moving_plane({0, 0, 0}, {0, 0, 1}, {0, 0, 0}, {W, 0, 0}));
  sc.start(dt);
  // slip when m g sin(theta) = mu (m g cos(theta) - m W^2 rho): solved by Newton
  double th = std::atan(mu);
  for (int k = 0; k < 20; ++k)
    th -= (std::sin(th) - mu * (std::cos(th) - W * W * rho / g)) / (std::cos(th) + mu * std::sin(th));
  double th_slip = -1, worst_n = 0, worst_held = 0;
  while (sc.s.time < 1.2 * th / W) {
    sc.step();
    const double t = sc.s.time;
    const Wall& w = sc.s.walls.list[0];
    // n(t) = R_x(W t) (0, 0, 1) = (0, -sin W t, cos W t)
    worst_n = std::max({worst_n, std::abs(w.n[0]), std::abs(w.n[1] + std::sin(W * t)),
                        std::abs(w.n[2] - std::cos(W * t))});
    if (th_slip < 0 && sc.friction_use(mu) >= 1 - 1e-9) th_slip = W * t;
    if (th_slip < 0) {  // held: the centre stays on the normal through the axis
      const double along = sc.s.particles.y[0] * w.n[2] - sc.s.particles.z[0] * w.n[1];
      worst_held = std::max(worst_held, std::abs(along));
    }
  }
  // ~70,000 Rodrigues steps, each exact to rounding (~1e-16): 1e-11 even if all add up
  EXPECT_LT(worst_n, 1e-11) << "the normal against R(W t) n0";
  // the slip is seen at a step: the tilt of one step (W dt = 5e-6 rad) and as much again
  // for the tangential spring's lag behind the load: 1e-5 rad
  EXPECT_NEAR(th_slip, th, 1e-5) << "atan(mu) = " << std::atan(mu);
  // held: the spring's stretch mu m g / k_t (~0.2 um) at most
  EXPECT_LT(worst_held, 1e-6);
  // sliding afterwards: the grain has left the axis down the slope (-y)
  EXPECT_LT(sc.s.particles.y[0] * sc.s.walls.list[0].n[2] - sc.s.particles.z[0] * sc.s.walls.list[0].n[1], -1e-6);
  std::printf("[ measured ] |n - R(Wt) n0| max %.3g; slip angle - predicted = %.3g rad (atan(mu) = %.6f, "
              "predicted %.6f); held within %.3g m\n", worst_n, th_slip - th, std::atan(mu), th, worst_held);
}

// A grain at rest 100 radii from the axis, 2 radii above a floor that turns up towards it
// at 1 rad/s: its far part arrives at 0.1 m/s, 40 skins in 2 ms, with no particle moving
// to trigger a rebuild. The grain must be struck and thrown off, not passed through.
TEST(TurningPlanes, AGrainFarFromTheAxisIsStruckNotPassedThrough) {
  const double W = 1.0, L = 0.1, dt = 1e-6;
  GrainScene sc(0.3);
  sc.s.particles.add(1, L, 0, 3 * r, r, 2500.0, 0);
  // turning about -y lifts the +x side: n(t) = (-sin W t, 0, cos W t)
  sc.s.walls.list.push_back(moving_plane({0, 0, 0}, {0, 0, 1}, {0, 0, 0}, {0, -W, 0}));
  sc.start(dt);
  const double t_hit = std::atan(2 * r / L) / W;
  while (sc.s.time < 3 * t_hit) sc.step();
  const Wall& w = sc.s.walls.list[0];
  const auto& P = sc.s.particles;
  const double dist = w.n[0] * P.x[0] + w.n[1] * P.y[0] + w.n[2] * P.z[0] - w.offset;
  const double vn = w.n[0] * P.vx[0] + w.n[1] * P.vy[0] + w.n[2] * P.vz[0];
  EXPECT_GT(dist, r) << "the grain must stay on the domain side of the plane";
  // thrown off at more than the plane's speed there (W L), less than twice it
  EXPECT_GT(vn, W * L);
  EXPECT_LT(vn, 2 * W * L);
  std::printf("[ measured ] distance from the plane %.3g r, normal speed %.3g W L, rebuilds %lld\n", dist / r,
              vn / (W * L), static_cast<long long>(sc.engine->stats().rebuilds));
}
