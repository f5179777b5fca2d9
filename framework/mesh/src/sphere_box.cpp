// The exact sphere-box volume (grainlab/mesh/sphere_box.hpp). Moved here from the servos'
// interior measurement so the solid volume fraction and the interior share one
// implementation (tests: tests/servo/test_interior.cpp SphereBoxVolume, tests/mesh).
#include "grainlab/mesh/sphere_box.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <span>

#include "sphere_grid.hpp"

namespace grainlab::mesh {

namespace {

constexpr double kPi = std::numbers::pi;

// Area of the disc of radius R intersected with [0, a] x [0, b], a, b >= 0:
// int_0^a min(b, sqrt(R^2 - x^2)) dx. The chord at height b meets x = xb = sqrt(R^2 - b^2);
// with P(x) = int_0^x sqrt(R^2 - t^2) dt = (x sqrt(R^2 - x^2) + R^2 asin(x / R)) / 2 the
// area is b xb + P(a) - P(xb) (or a b when the corner (a, b) is inside the disc).
double quadrant_rect(double R, double a, double b) {
  a = std::min(a, R);
  b = std::min(b, R);
  const double R2 = R * R;
  if (a * a + b * b <= R2) return a * b;
  const double xb = std::sqrt(std::max(0.0, R2 - b * b));
  auto P = [&](double x) {
    return 0.5 * (x * std::sqrt(std::max(0.0, R2 - x * x)) + R2 * std::asin(std::min(1.0, x / R)));
  };
  return b * xb + P(a) - P(xb);
}

// Signed: the area between the origin and the corner (x, y), negative per negative side.
double signed_quadrant_rect(double R, double x, double y) {
  const double v = quadrant_rect(R, std::abs(x), std::abs(y));
  return (x < 0) != (y < 0) ? -v : v;
}

}  // namespace

double disc_rectangle_area(double rho, double x0, double x1, double y0, double y1) {
  if (!(rho > 0)) return 0.0;
  x0 = std::max(x0, -rho);
  x1 = std::min(x1, rho);
  y0 = std::max(y0, -rho);
  y1 = std::min(y1, rho);
  if (!(x1 > x0) || !(y1 > y0)) return 0.0;
  return signed_quadrant_rect(rho, x1, y1) - signed_quadrant_rect(rho, x0, y1) -
         signed_quadrant_rect(rho, x1, y0) + signed_quadrant_rect(rho, x0, y0);
}

double sphere_box_volume(const std::array<double, 3>& c, double r, const std::array<double, 3>& lo,
                         const std::array<double, 3>& hi) {
  if (!(r > 0)) return 0.0;
  double u0[3], u1[3];
  int ncut = 0, axis = -1;
  for (int a = 0; a < 3; ++a) {
    u0[a] = lo[a] - c[a];
    u1[a] = hi[a] - c[a];
    if (!(u1[a] > u0[a]) || u1[a] <= -r || u0[a] >= r) return 0.0;
    const bool cut = u0[a] > -r || u1[a] < r;
    u0[a] = std::max(u0[a], -r);
    u1[a] = std::min(u1[a], r);
    if (cut) {
      ++ncut;
      axis = a;
    }
  }
  if (ncut == 0) return 4.0 / 3.0 * kPi * r * r * r;
  // Exact shortcuts before the expansion (the mesh's cells at a sphere's bounding-box
  // corners are often wholly outside it, small cells in a large sphere wholly inside): the
  // box's nearest point farther than r -> 0; its farthest corner within r -> its volume.
  double near2 = 0, far2 = 0;
  for (int a = 0; a < 3; ++a) {
    const double n = u0[a] > 0 ? u0[a] : (u1[a] < 0 ? -u1[a] : 0.0);
    const double f = std::max(-u0[a], u1[a]);
    near2 += n * n;
    far2 += f * f;
  }
  if (near2 >= r * r) return 0.0;
  if (far2 <= r * r) return (u1[0] - u0[0]) * (u1[1] - u0[1]) * (u1[2] - u0[2]);
  if (ncut == 1) {
    const double a = u0[axis], b = u1[axis];
    if (b >= r) {  // cap above a: height h = r - a
      const double h = r - a;
      return kPi * h * h * (3 * r - h) / 3;
    }
    if (a <= -r) {  // cap below b
      const double h = r + b;
      return kPi * h * h * (3 * r - h) / 3;
    }
    // slab a < z < b: pi int (r^2 - z^2) dz, factored so a thin slab keeps its digits
    return kPi * (b - a) * (r * r - (a * a + a * b + b * b) / 3);
  }
  // Cut on two or three axes: the box expanded into closed-form half-space cuts of the
  // ball (sphere_grid.hpp), the same kernel as the mesh's pieces.
  double v = 0;
  const double xs[2] = {lo[0], hi[0]}, ys[2] = {lo[1], hi[1]}, zs[2] = {lo[2], hi[2]};
  detail::sphere_grid_volumes(c, r, {std::span<const double>(xs), std::span<const double>(ys),
                                     std::span<const double>(zs)}, std::span<double>(&v, 1));
  return v;
}

}  // namespace grainlab::mesh
