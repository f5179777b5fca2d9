// The interior measurement (grainlab/cell_test/interior.hpp): the exact sphere-box volume
// (grainlab/mesh/sphere_box.hpp, shared with the mesh library)
// against closed forms and symmetries, and the interior state of known lattices.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <vector>

#include "grainlab/cell_test/interior.hpp"
#include "grainlab/errors.hpp"
#include "grainlab/mesh/sphere_box.hpp"

using namespace grainlab;
using grainlab::mesh::disc_rectangle_area;
using grainlab::mesh::sphere_box_volume;
using V3 = std::array<double, 3>;

namespace {

constexpr double kPi = std::numbers::pi;
double sphere(double r) { return 4.0 / 3.0 * kPi * r * r * r; }
double cap(double r, double h) { return kPi * h * h * (3 * r - h) / 3; }
// Slab a < z < b of a sphere centred at 0: pi (r^2 (b - a) - (b^3 - a^3) / 3), as the
// antiderivative difference in long double (x87: 64-bit mantissa; the thin slab's
// cancellation r / (b - a) then still leaves double precision; the code factors it).
double slab(double r, double a, double b) {
  auto F = [&](long double z) {
    return std::numbers::pi_v<long double> * ((long double)r * r * z - z * z * z / 3);
  };
  return double(F(b) - F(a));
}
double rel(double got, double want) { return std::abs(got - want) / std::abs(want); }

}  // namespace

TEST(SphereBoxVolume, InsideOutside) {
  const double r = 0.7e-3;
  const V3 c{1e-3, 2e-3, -3e-3};
  // Fully inside, touching the faces from inside: the closed form exactly.
  EXPECT_EQ(sphere_box_volume(c, r, {c[0] - r, c[1] - r, c[2] - r}, {c[0] + r, c[1] + r, c[2] + r}),
            sphere(r));
  EXPECT_EQ(sphere_box_volume(c, r, {-1, -1, -1}, {1, 1, 1}), sphere(r));
  // Fully outside (a face touching the sphere from outside, or far away): 0.
  EXPECT_EQ(sphere_box_volume(c, r, {c[0] + r, -1, -1}, {1, 1, 1}), 0.0);
  EXPECT_EQ(sphere_box_volume(c, r, {-1, -1, -1}, {1, 1, c[2] - r}), 0.0);
  EXPECT_EQ(sphere_box_volume(c, r, {5, 5, 5}, {6, 6, 6}), 0.0);
  // An empty box and a sphere of radius 0.
  EXPECT_EQ(sphere_box_volume(c, r, {0, 0, 0}, {0, 1, 1}), 0.0);
  EXPECT_EQ(sphere_box_volume(c, 0.0, {-1, -1, -1}, {1, 1, 1}), 0.0);
}

TEST(SphereBoxVolume, OnePlaneIsACap) {
  // One plane at distance d from the centre: the cap pi h^2 (3r - h) / 3 on either side.
  // Closed form against closed form: 1e-14 relative (a few ulps of the cap expression).
  // The same cap halved by a plane through the centre goes through the half-space
  // expansion: the mirror symmetry makes it exactly half. Its error is round-off of the
  // sphere's volume (the closed form of a thin piece is a difference of O(1) terms), so the tolerance is 1e-15 of the sphere volume (relative to a tiny cap it is larger:
  // ~1e-11 for h = 0.001 r, printed).
  const double r = 1.3;
  const V3 c{0.1, -0.2, 0.3};
  double worst_cap = 0, worst_half = 0, worst_half_rel = 0;
  for (int axis = 0; axis < 3; ++axis)
    for (double d = -0.999; d < 1.0; d += 0.037) {
      V3 lo{-10, -10, -10}, hi{10, 10, 10};
      lo[axis] = c[axis] + d * r;  // keeps the part above: h = r - d r
      const double h = r - d * r;
      worst_cap = std::max(worst_cap, rel(sphere_box_volume(c, r, lo, hi), cap(r, h)));
      V3 lo2{-10, -10, -10}, hi2{10, 10, 10};
      hi2[axis] = c[axis] - d * r;  // the part below
      worst_cap = std::max(worst_cap, rel(sphere_box_volume(c, r, lo2, hi2), cap(r, h)));
      const int other = (axis + 1) % 3;
      lo[other] = c[other];
      const double half = sphere_box_volume(c, r, lo, hi);
      worst_half = std::max(worst_half, std::abs(half - 0.5 * cap(r, h)) / sphere(r));
      worst_half_rel = std::max(worst_half_rel, rel(half, 0.5 * cap(r, h)));
    }
  std::printf("  cap: worst relative error %.2e (closed form); half cap (expansion): %.2e of "
              "the sphere volume, %.2e relative\n", worst_cap, worst_half, worst_half_rel);
  EXPECT_LT(worst_cap, 1e-14);
  EXPECT_LT(worst_half, 1e-15);
}

TEST(SphereBoxVolume, PlanesThroughTheCentre) {
  // 1/2, 1/4, 1/8 of the sphere exactly (by symmetry); 4e-16 relative = a few ulps (the
  // expansion's terms add up to round-off).
  const double r = 2.5e-4;
  const V3 c{1e-3, 1e-3, 1e-3};
  const double V = sphere(r);
  double worst = 0;
  for (int axis = 0; axis < 3; ++axis) {
    V3 lo{0, 0, 0}, hi{1, 1, 1};
    lo[axis] = c[axis];
    worst = std::max(worst, rel(sphere_box_volume(c, r, lo, hi), V / 2));
    V3 lo4 = lo;
    lo4[(axis + 1) % 3] = c[(axis + 1) % 3];
    worst = std::max(worst, rel(sphere_box_volume(c, r, lo4, hi), V / 4));
    V3 hi4 = hi;  // the other quarter: upper bound at the centre
    hi4[(axis + 1) % 3] = c[(axis + 1) % 3];
    worst = std::max(worst, rel(sphere_box_volume(c, r, lo, hi4), V / 4));
  }
  for (int oct = 0; oct < 8; ++oct) {
    V3 lo{0, 0, 0}, hi{1, 1, 1};
    for (int a = 0; a < 3; ++a) (oct >> a & 1 ? lo : hi)[a] = c[a];
    worst = std::max(worst, rel(sphere_box_volume(c, r, lo, hi), V / 8));
  }
  std::printf("  planes through the centre: worst relative error %.2e\n", worst);
  EXPECT_LT(worst, 4e-16 * 10);
}

TEST(SphereBoxVolume, ThinSlab) {
  // A slab thinner than the sphere (a < z < b, both inside), against the antiderivative
  // (the closed-form path): 1e-14 relative (a few ulps). Halved by a plane through the
  // centre, or as four quarters (the half-space expansion): round-off of the sphere volume, 1e-15 of it (relative to a
  // 0.001 r slab that is ~1e-12, printed).
  const double r = 1.0;
  const V3 c{0, 0, 0};
  double worst = 0, worst_q = 0, worst_q_rel = 0;
  auto quad = [&](double got, double want) {
    worst_q = std::max(worst_q, std::abs(got - want) / sphere(r));
    worst_q_rel = std::max(worst_q_rel, rel(got, want));
  };
  for (double a : {-0.95, -0.5, -0.01, 0.2, 0.7}) {
    for (double t : {1e-3, 0.05, 0.3}) {
      const double b = a + t;
      const double want = slab(r, a, b);
      worst = std::max(worst, rel(sphere_box_volume(c, r, {-2, -2, a}, {2, 2, b}), want));
      worst = std::max(worst, rel(sphere_box_volume(c, r, {a, -2, -2}, {b, 2, 2}), want));
      quad(sphere_box_volume(c, r, {-2, 0, a}, {2, 2, b}), want / 2);
      quad(sphere_box_volume(c, r, {a, -2, 0}, {b, 2, 2}), want / 2);
      // A box thinner than the sphere in two directions, the four quarters of a thin slab
      // add up to it.
      double sum = 0;
      for (int q = 0; q < 4; ++q)
        sum += sphere_box_volume(c, r, {q & 1 ? 0.0 : -2.0, q & 2 ? 0.0 : -2.0, a},
                                 {q & 1 ? 2.0 : 0.0, q & 2 ? 2.0 : 0.0, b});
      quad(sum, want);
    }
  }
  std::printf("  thin slab: worst relative error %.2e (closed form); expansion %.2e of the "
              "sphere volume, %.2e relative\n", worst, worst_q, worst_q_rel);
  EXPECT_LT(worst, 1e-14);
  EXPECT_LT(worst_q, 1e-15);
}

TEST(SphereBoxVolume, ContinuousAsAFaceSweepsThrough) {
  // The upper x face of a box that also cuts y and z (the half-space expansion with
  // corners) sweeps through the sphere, including the positions where the formula changes
  // (the face at a corner's or a side's distance, at the sphere's edge: the switch to the
  // closed forms).
  // Between near-equal positions x and x + dx (dx = 1e-9 r) the volume changes by
  // dx A(x) (A: the cross-section, O(dx^2) beyond); a jump at a formula switch would show
  // as a deviation above round-off, which is ~1e-16 of the volume: tolerance 1e-14 V.
  const double r = 1.0, dx = 1e-9;
  const V3 c{0, 0, 0};
  const double y0 = 0.3, z0 = -0.4;
  std::vector<double> xs;
  for (int k = 0; k <= 400; ++k) xs.push_back(-r + 2 * r * k / 400.0);
  // the breakpoints of the formula in x: |y0|, |z0|, corner sqrt(y0^2 + z0^2), r
  for (double d : {y0, z0, std::hypot(y0, z0)}) {
    const double x = std::sqrt(r * r - d * d);
    for (double s : {-1.0, 1.0}) xs.push_back(s * x), xs.push_back(s * x - dx);
  }
  for (double d : {std::abs(y0), std::abs(z0), std::hypot(y0, z0)}) xs.push_back(d - dx), xs.push_back(-d);
  xs.push_back(r - dx);
  xs.push_back(-r);
  std::sort(xs.begin(), xs.end());
  const double V = sphere(r);
  double worst = 0, prev = -1;
  bool monotone = true;
  for (double x : xs) {
    const double v0 = sphere_box_volume(c, r, {-2, y0, z0}, {x, 2, 2});
    const double v1 = sphere_box_volume(c, r, {-2, y0, z0}, {std::min(x + dx, r), 2, 2});
    const double step = (std::min(x + dx, r) - x) *
                        disc_rectangle_area(std::sqrt(std::max(0.0, r * r - x * x)), y0, 2, z0, 2);
    worst = std::max(worst, std::abs(v1 - v0 - step) / V);
    monotone = monotone && v0 >= prev - 1e-15 * V;
    prev = v0;
  }
  std::printf("  face sweep: worst deviation from dx A(x) %.2e of the sphere volume\n", worst);
  EXPECT_LT(worst, 1e-14);
  EXPECT_TRUE(monotone);
}

TEST(SphereBoxVolume, MirrorSymmetry) {
  // Mirroring the box about a plane through the centre (per axis), and permuting the axes,
  // gives the same volume: to round-off of the sphere volume (1e-14, ~1e-16 measured).
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  const double r = 1.0;
  const V3 c{0.25, -0.5, 1.0};
  double worst = 0;
  for (int t = 0; t < 300; ++t) {
    V3 lo, hi;
    for (int a = 0; a < 3; ++a) {
      const double p = u(rng), q = u(rng);
      lo[a] = c[a] + std::min(p, q);
      hi[a] = c[a] + std::max(p, q);
    }
    const double v = sphere_box_volume(c, r, lo, hi);
    for (int m = 1; m < 8; ++m) {
      V3 l2 = lo, h2 = hi;
      for (int a = 0; a < 3; ++a)
        if (m >> a & 1) l2[a] = 2 * c[a] - hi[a], h2[a] = 2 * c[a] - lo[a];
      worst = std::max(worst, std::abs(sphere_box_volume(c, r, l2, h2) - v) / sphere(r));
    }
    // axes permuted (x, y, z) -> (y, z, x), with the centre permuted alike
    const V3 cp{c[1], c[2], c[0]}, lp{lo[1], lo[2], lo[0]}, hp{hi[1], hi[2], hi[0]};
    worst = std::max(worst, std::abs(sphere_box_volume(cp, r, lp, hp) - v) / sphere(r));
  }
  std::printf("  mirror symmetry: worst difference %.2e of the sphere volume\n", worst);
  EXPECT_LT(worst, 1e-14);
}

namespace {

// A lattice of touching spheres of radius r in a SimState with a six-wall cell, the walls
// `margin` outside the measurement box [o, o + n a) (a: the cubic cell side, `basis` the
// sites of one cell in units of a); particle-particle contacts (overlap set > 0) between
// touching neighbours.
struct LatticeState {
  SimState s;
  std::vector<std::uint32_t> ci, cj;
  std::vector<double> ov;
};
void build(LatticeState& L, double r, double a, const std::vector<V3>& basis, int n, const V3& o,
           double margin) {
  SimState& s = L.s;
  // Offsets o in (0, 2a]: sites from -2a to (n + 5) a cover the box, the spheres it cuts
  // and the neighbours of those inside.
  const int lo = -2;
  const int cells = n + 7;
  std::vector<V3> pos;
  for (int i = 0; i < cells; ++i)
    for (int j = 0; j < cells; ++j)
      for (int k = 0; k < cells; ++k)
        for (const V3& b : basis)
          pos.push_back({(lo + i + b[0]) * a, (lo + j + b[1]) * a, (lo + k + b[2]) * a});
  for (std::size_t p = 0; p < pos.size(); ++p)
    s.particles.add(std::int64_t(p), pos[p][0], pos[p][1], pos[p][2], r, 2650, 0);
  for (std::size_t p = 0; p < pos.size(); ++p)
    for (std::size_t q = p + 1; q < pos.size(); ++q) {
      const double d = std::hypot(pos[p][0] - pos[q][0], pos[p][1] - pos[q][1], pos[p][2] - pos[q][2]);
      if (d < 2 * r * (1 + 1e-9)) {
        L.ci.push_back(std::uint32_t(p));
        L.cj.push_back(std::uint32_t(q));
        L.ov.push_back(1e-9 * r);
      }
    }
  s.pp.n = L.ci.size();
  s.pp.i = L.ci;
  s.pp.j = L.cj;
  s.pp.overlap = L.ov;
  s.walls.cell.present = true;
  for (int ax = 0; ax < 3; ++ax)
    for (int side = 0; side < 2; ++side) {
      Wall w;
      w.n = {0, 0, 0};
      w.n[ax] = side ? -1.0 : 1.0;
      w.offset = side ? -(o[ax] + n * a + margin) : o[ax] - margin;
      s.walls.cell.index[ax][side] = int(s.walls.list.size());
      s.walls.list.push_back(w);
    }
}

void check_lattice(const char* name, double r, double a, const std::vector<V3>& basis,
                   double fraction, double z) {
  // By periodicity a box of n whole periods holds n^3 cells' worth of solid whatever its
  // offset: the solid fraction is exact, up to the round-off of summing ~1000 sphere pieces
  // (tolerance 1e-12 relative). Centres in the half-open box: n^3 per basis site; each has
  // its full set of touching neighbours, so Z is the lattice's.
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double worst = 0;
  for (int t = 0; t < 4; ++t) {
    const int n = 2 + t % 2;
    const V3 o{u(rng) * a + 1e-3, u(rng) * a + 1e-3, u(rng) * a + 1e-3};
    LatticeState L;
    build(L, r, a, basis, n, o, 0.37 * a);
    const cell_test::InteriorState in = cell_test::interior_state(L.s, 0.37 * a);
    const double frac = 1 - in.porosity;
    worst = std::max(worst, rel(frac, fraction));
    EXPECT_NEAR(in.box_volume, std::pow(n * a, 3), 1e-12 * std::pow(n * a, 3));
    EXPECT_NEAR(in.void_ratio, (1 - fraction) / fraction, 1e-11);
    EXPECT_EQ(in.particles, std::size_t(n * n * n) * basis.size());
    EXPECT_DOUBLE_EQ(in.coordination, z);
  }
  std::printf("  %s: solid fraction worst relative error %.2e\n", name, worst);
  EXPECT_LT(worst, 1e-12);
}

}  // namespace

TEST(InteriorState, SimpleCubicLatticeAtRandomOffsets) {
  const double r = 0.5e-3;
  check_lattice("simple cubic", r, 2 * r, {{0, 0, 0}}, kPi / 6, 6);
}

TEST(InteriorState, BodyCentredCubicLattice) {
  const double r = 0.5e-3;
  check_lattice("bcc", r, 4 * r / std::sqrt(3.0), {{0, 0, 0}, {0.5, 0.5, 0.5}},
                kPi * std::sqrt(3.0) / 8, 8);
}

TEST(InteriorState, FaceCentredCubicLattice) {
  const double r = 0.5e-3;
  check_lattice("fcc", r, 2 * std::sqrt(2.0) * r,
                {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}}, kPi / (3 * std::sqrt(2.0)), 12);
}

TEST(InteriorState, MarginLeavingNoVolumeIsAnError) {
  LatticeState L;
  build(L, 0.5e-3, 1e-3, {{0, 0, 0}}, 2, {1e-3, 1e-3, 1e-3}, 1e-3);
  EXPECT_THROW(cell_test::interior_state(L.s, 3e-3), RunError);
}
