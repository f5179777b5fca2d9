#pragma once
// The unit ball cut by one, two or three half-spaces {x_i > t_i}, t_i >= 0, in closed form:
// the building blocks from which sphere_grid.cpp assembles any box by the mirror symmetry
// (docs/mesh.md "Solid volume fraction"). Private to the mesh library.
//
// Each volume comes from the divergence theorem with the field x / 3: the region's volume
// is (S - sum_i t_i A_i) / 3, S the area of its part of the sphere and A_i that of its flat
// face on x_i = t_i. S follows from Gauss-Bonnet: the arc on x_i = t_i has geodesic
// curvature t_i / rho_i (rho_i = sqrt(1 - t_i^2), length rho_i phi_i), and the corner
// where planes i, j meet the sphere turns by pi/2 + atan(t_i t_j / s_ij),
// s_ij = sqrt(1 - t_i^2 - t_j^2) the height of that corner. Everything is an arctangent
// of finite arguments: no singular end, no quadrature.
#include <cmath>
#include <numbers>

namespace grainlab::mesh::detail {

constexpr double kHalfPi = std::numbers::pi / 2;

// {x > t}: the cap of height 1 - t.
inline double ball_cut1(double t) {
  if (!(t < 1)) return 0.0;
  const double h = 1 - t;
  return std::numbers::pi / 3 * h * h * (2 + t);
}

// What a pair of planes x_i = a, x_j = b (a, b >= 0) shares between its wedge and the
// corners it bounds: the corner height s and the angles atan(a / s), atan(b / s),
// atan(a b / s). `meets` is false when the planes meet outside the ball (a^2 + b^2 >= 1).
struct Edge {
  double a = 0, b = 0, s = 0, ta = 0, tb = 0, g = 0;
  bool meets = false;
};

inline Edge ball_edge(double a, double b) {
  Edge e;
  e.a = a;
  e.b = b;
  const double s2 = 1 - a * a - b * b;
  if (!(s2 > 0)) return e;
  // s > 0 here, so atan of the quotient (cheaper than atan2; an overflow to inf gives pi/2)
  e.s = std::sqrt(s2);
  const double inv = 1 / e.s;
  e.ta = std::atan(a * inv);
  e.tb = std::atan(b * inv);
  e.g = std::atan(a * b * inv);
  e.meets = true;
  return e;
}

// {x_i > a, x_j > b}: S = pi - 2 a psi_a - 2 b psi_b - 2 g with psi_a = acos(b / rho_a)
// = pi/2 - tb the arc's angle, flat faces A_a = rho_a^2 psi_a - b s (circular segments).
inline double ball_cut2(const Edge& e) {
  if (!e.meets) return 0.0;
  const double a = e.a, b = e.b;
  const double psi_a = kHalfPi - e.tb, psi_b = kHalfPi - e.ta;
  return (std::numbers::pi - a * (3 - a * a) * psi_a - b * (3 - b * b) * psi_b - 2 * e.g +
          2 * a * b * e.s) / 3;
}

// {x > a, y > b, z > c} from the three edges xy = (a, b), xz = (a, c), yz = (b, c): the
// spherical triangle S = pi/2 - sum t_i phi_i - sum g_ij, with phi_x = pi/2 - atan(b / s_xy)
// - atan(c / s_xz) the angle of the arc on x = a, and the flat faces
// A_x = rho_a^2 phi_x / 2 - (b s_xy + c s_xz) / 2 + b c.
inline double ball_cut3(const Edge& xy, const Edge& xz, const Edge& yz) {
  const double a = xy.a, b = xy.b, c = xz.b;
  if (!(a * a + b * b + c * c < 1)) return 0.0;
  const double phi_x = kHalfPi - xy.tb - xz.tb;
  const double phi_y = kHalfPi - xy.ta - yz.tb;
  const double phi_z = kHalfPi - xz.ta - yz.ta;
  const double arcs = a * (3 - a * a) * phi_x + b * (3 - b * b) * phi_y + c * (3 - c * c) * phi_z;
  return (kHalfPi - 0.5 * arcs - (xy.g + xz.g + yz.g) + a * b * xy.s + a * c * xz.s +
          b * c * yz.s - 3 * a * b * c) / 3;
}

}  // namespace grainlab::mesh::detail
