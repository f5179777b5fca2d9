// A wall's motion over one step and the velocity of its surface (walls.hpp). A cell wall
// translates along its normal at the speed its servo sets; a plane with a prescribed motion
// moves its point at `velocity` and turns about that point at `omega`.
#include <cmath>

#include "grainlab/walls.hpp"

namespace grainlab {

namespace {
using V = std::array<double, 3>;
double dot(const V& a, const V& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
V cross(const V& a, const V& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double norm(const V& a) { return std::sqrt(dot(a, a)); }

// v turned by the angle |w| dt about w (Rodrigues), renormalised so that n stays unit
// however many steps it turns.
V rotate(const V& v, const V& w, double dt) {
  const double wl = norm(w), th = wl * dt;
  const V k{w[0] / wl, w[1] / wl, w[2] / wl};
  const double c = std::cos(th), s = std::sin(th), kv = dot(k, v);
  const V kxv = cross(k, v);
  V r;
  for (int d = 0; d < 3; ++d) r[d] = v[d] * c + kxv[d] * s + k[d] * kv * (1 - c);
  const double l = norm(r);
  for (auto& x : r) x /= l;
  return r;
}
}  // namespace

V Wall::surface_velocity(const V& x) const {
  if (!prescribed) return {speed * n[0], speed * n[1], speed * n[2]};
  const V r{x[0] - point[0], x[1] - point[1], x[2] - point[2]};
  const V wr = cross(omega, r);
  return {velocity[0] + wr[0], velocity[1] + wr[1], velocity[2] + wr[2]};
}

void Wall::advance(double dt) {
  if (!prescribed) {  // a servo's wall: along n at `speed` (the offset as before, exactly)
    offset += dt * speed;
    for (int d = 0; d < 3; ++d) point[d] += dt * speed * n[d];
    displacement_since_build += std::abs(dt * speed);
    return;
  }
  // The plane's signed distance at a fixed x changes at (omega x n).(x - point) - n.velocity:
  // bounded over the particles by |omega x n| reach + |n.velocity|.
  // (reach grows first: the point may move away from the particles by |velocity| dt)
  reach += dt * norm(velocity);
  const double turn = rotates() ? norm(cross(omega, n)) * reach : 0.0;
  displacement_since_build += dt * (std::abs(dot(n, velocity)) + turn);
  for (int d = 0; d < 3; ++d) point[d] += dt * velocity[d];
  if (rotates()) n = rotate(n, omega, dt);
  offset = dot(n, point);
  speed = dot(n, velocity);
}

}  // namespace grainlab
