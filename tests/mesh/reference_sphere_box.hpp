#pragma once
// The former sphere_box_volume (before the closed-form half-space cuts replaced its
// quadrature), kept as the reference the tests hold the new one and the mesh's pieces to:
// the disc-rectangle area integrated along one axis by adaptive tanh-sinh quadrature
// between the breakpoints of its formula, at round-off (~120 us per sphere on a mesh).
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include "grainlab/mesh/sphere_box.hpp"

namespace grainlab::mesh::reference {

using grainlab::mesh::disc_rectangle_area;
constexpr double kPi = std::numbers::pi;
constexpr double kRelTol = 1e-11;

// Tanh-sinh (double exponential) nodes: x = tanh(pi/2 sinh t), weight
// pi/2 cosh t / cosh^2(pi/2 sinh t), on t = k h for |t| <= 4 (weights below 1e-36 beyond),
// nested levels h = 1/2, 1/4, ... (a level adds the odd multiples). Stored as the distance
// to the interval end, 1 - x = 2 / (1 + exp(2u)), so nodes near the ends keep their digits.
struct TanhSinh {
  static constexpr int kLevels = 8;  // h down to 1/256
  static constexpr double kH0 = 0.5, kTmax = 4.0;
  struct Node {
    double comp, w;
  };
  std::vector<Node> level[kLevels];
  double w0 = kPi / 2;  // the node t = 0 (x = 0)
  TanhSinh() {
    for (int l = 0; l < kLevels; ++l) {
      const double h = kH0 / double(1 << l);
      for (int k = 1; k * h <= kTmax; ++k) {
        if (l > 0 && k % 2 == 0) continue;
        const double t = k * h, u = kPi / 2 * std::sinh(t), ch = std::cosh(u);
        level[l].push_back({2.0 / (1.0 + std::exp(2 * u)), kPi / 2 * std::cosh(t) / (ch * ch)});
      }
    }
  }
  static const TanhSinh& get() {
    static const TanhSinh t;
    return t;
  }
  // int_a^b f, to round-off for integrands analytic inside (a, b) with algebraic end
  // behaviour (sqrt, x^(3/2)): levels from h = 1/8 on until two successive estimates
  // agree to kRelTol = 1e-11, or abs_tol. The error falls like exp(-c / h), so the digits
  // about double per level: the finer estimate is then at round-off (tests: mirrored boxes
  // agree to 1.5e-15 of the sphere volume; 1e-9 / 1e-10 left 5e-15 there at 0.6 / 0.7 x
  // the time; 1e-12 changed nothing at 1.2 x).
  template <class F>
  double integrate(F&& f, double a, double b, double abs_tol) const {
    const double half = 0.5 * (b - a);
    if (!(half > 0)) return 0.0;
    double sum = w0 * f(a + half);
    double prev = 0;
    for (int l = 0; l < kLevels; ++l) {
      for (const Node& n : level[l]) {
        const double d = half * n.comp;
        sum += n.w * (f(a + d) + f(b - d));
      }
      const double est = sum * (kH0 / double(1 << l)) * half;
      if (l >= 2 && std::abs(est - prev) <= std::max(kRelTol * std::abs(est), abs_tol)) return est;
      prev = est;
    }
    return prev;
  }
};

inline double sphere_box_volume(const std::array<double, 3>& c, double r, const std::array<double, 3>& lo,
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
  // Exact shortcuts before any quadrature (the mesh's cells at a sphere's bounding-box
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
  // Integrate the disc-rectangle area along one axis k: A(t) = area(disc of radius
  // sqrt(r^2 - t^2) and the box's rectangle in the other two axes p, q). k is the axis
  // with the most cut planes (its planes become integration limits, which cost nothing,
  // and the rectangle keeps the fewest cut sides). A's formula changes where the disc
  // radius equals the distance of a cut side (|x|) or of a corner (sqrt(x^2 + y^2)); there
  // A has sqrt or x^(3/2) behaviour, so the pieces between those t are integrated
  // separately.
  int k = 0, most = -1;
  for (int a = 0; a < 3; ++a) {
    const int n = int(u0[a] > -r) + int(u1[a] < r);
    if (n > most) most = n, k = a;
  }
  const int p = (k + 1) % 3, q = (k + 2) % 3;
  const double r2 = r * r;
  double brk[2 + 2 * 8];
  int nb = 0;
  brk[nb++] = u0[k];
  auto add = [&](double d2) {
    if (!(d2 < r2)) return;  // a side or corner at the sphere's distance or beyond
    const double tb = std::sqrt(r2 - d2);
    if (tb < u1[k] && tb > u0[k]) brk[nb++] = tb;
    if (-tb < u1[k] && -tb > u0[k]) brk[nb++] = -tb;
  };
  const double xs[2] = {u0[p], u1[p]}, ys[2] = {u0[q], u1[q]};
  for (double x : xs) add(x * x);
  for (double y : ys) add(y * y);
  for (double x : xs)
    for (double y : ys) add(x * x + y * y);
  brk[nb++] = u1[k];
  std::sort(brk, brk + nb);
  auto area = [&](double t) {
    return disc_rectangle_area(std::sqrt(std::max(0.0, r2 - t * t)), u0[p], u1[p], u0[q], u1[q]);
  };
  const TanhSinh& ts = TanhSinh::get();
  double v = 0;
  for (int m = 0; m + 1 < nb; ++m)
    if (brk[m + 1] > brk[m])
      v += ts.integrate(area, brk[m], brk[m + 1], 1e-17 * kPi * r2 * (brk[m + 1] - brk[m]));
  return v;
}

}  // namespace grainlab::mesh::reference
