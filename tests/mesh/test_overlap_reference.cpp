// The closed-form overlap (the half-space cuts behind Weights::Exact and sphere_box_volume)
// against the former tanh-sinh quadrature (reference_sphere_box.hpp) on random and
// degenerate sphere-mesh configurations, and the two timed on the paper-sized scene.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <vector>

#include "grainlab/mesh/particle_cells.hpp"
#include "grainlab/mesh/sphere_box.hpp"
#include "packing.hpp"
#include "reference_sphere_box.hpp"

using namespace grainlab::mesh;

namespace {

constexpr double kPi = std::numbers::pi;
double sphere(double r) { return 4.0 / 3.0 * kPi * r * r * r; }

// Worst |new - reference| / V_p over every entry of the table of one sphere on mesh m, and
// of its clipped part; also checks inside + clipped = V_p.
struct Worst {
  double piece = 0, clipped = 0, conservation = 0;
  std::size_t pieces = 0;
  void add(const Worst& w) {
    piece = std::max(piece, w.piece);
    clipped = std::max(clipped, w.clipped);
    conservation = std::max(conservation, w.conservation);
    pieces += w.pieces;
  }
};

Worst compare(const StructuredMesh& m, const Vec3& c, double r) {
  const double px[1] = {c[0]}, py[1] = {c[1]}, pz[1] = {c[2]}, pr[1] = {r};
  const ParticleCells t = particle_cells(m, Spheres{px, py, pz, pr}, Weights::Exact);
  const double V = sphere(r);
  Worst w;
  for (std::size_t e = 0; e < t.cell.size(); ++e) {
    const Index3 ijk = m.ijk(t.cell[e]);
    Vec3 lo, hi;
    for (int a = 0; a < 3; ++a) lo[a] = m.nodes(a)[ijk[a]], hi[a] = m.nodes(a)[ijk[a] + 1];
    w.piece = std::max(w.piece, std::abs(t.volume[e] - reference::sphere_box_volume(c, r, lo, hi)) / V);
  }
  const double clipped = V - reference::sphere_box_volume(c, r, m.box().lo, m.box().hi);
  w.clipped = std::abs(t.clipped[0] - clipped) / V;
  w.conservation = std::abs(t.inside[0] + t.clipped[0] - V) / V;
  w.pieces = t.cell.size();
  return w;
}

}  // namespace

TEST(OverlapReference, PiecesMatchTheQuadrature) {
  // 2,400 meshes with one sphere each: cells from 1/12 of the radius (thin on one or two
  // axes) to 8 radii (the sphere in one to eight cells, cut by one face), centres random,
  // on a node, on a face, on an edge, at a face's distance r (tangent) or 1e-9 r inside
  // it, and spheres reaching beyond the walls (clipped). Tolerance 1e-12 of V_p per piece
  // (both methods are at round-off of V_p, ~1e-15; a wrong closed form shows at 1e-3 or
  // more, an unstable one near a degenerate case well above 1e-12).
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Worst all;
  const char* kinds[] = {"random", "on a node", "on a face", "on an edge", "tangent", "near-tangent"};
  Worst by_kind[6];
  for (int trial = 0; trial < 2400; ++trial) {
    const double r = 0.5 + u(rng);
    Index3 n;
    Box box;
    // cell sizes from r / 12 to 8 r, coarsened on the finest axis until the reference
    // has at most 400 cells to integrate
    double h[3];
    for (int a = 0; a < 3; ++a) h[a] = r * std::exp(std::log(1.0 / 12) + u(rng) * std::log(96.0));
    for (;;) {
      for (int a = 0; a < 3; ++a) n[a] = std::max(1, int(std::ceil(2.6 * r / h[a])));
      if (n[0] * n[1] * n[2] <= 400) break;
      *std::min_element(h, h + 3) *= 1.5;
    }
    for (int a = 0; a < 3; ++a) {
      box.lo[a] = -0.3 * r - u(rng) * h[a];
      box.hi[a] = box.lo[a] + n[a] * h[a];
    }
    const StructuredMesh m(n, box);
    const int kind = trial % 6;
    Vec3 c;
    for (int a = 0; a < 3; ++a) c[a] = box.lo[a] + u(rng) * (box.hi[a] - box.lo[a]);
    auto node = [&](int a) { return m.nodes(a)[std::size_t(u(rng) * (n[a] + 1)) % (n[a] + 1)]; };
    const int a0 = int(u(rng) * 3) % 3, a1 = (a0 + 1) % 3;
    if (kind == 1) c = {node(0), node(1), node(2)};
    if (kind == 2 || kind == 3) c[a0] = node(a0);
    if (kind == 3) c[a1] = node(a1);
    if (kind == 4 || kind == 5) {
      const double s = u(rng) < 0.5 ? -1 : 1, eps = kind == 5 ? 1e-9 * r : 0.0;
      c[a0] = node(a0) + s * (r - eps);  // touching the face x_a0 = node from one side
      c[a1] = node(a1) + (u(rng) < 0.5 ? -1 : 1) * (r - eps);  // and a second face
    }
    const Worst w = compare(m, c, r);
    by_kind[kind].add(w);
    all.add(w);
  }
  for (int k = 0; k < 6; ++k)
    std::printf("  %-12s %7zu pieces: worst |new - quadrature| %.2e of V_p, clipped %.2e, "
                "inside + clipped - V_p %.2e\n", kinds[k], by_kind[k].pieces, by_kind[k].piece,
                by_kind[k].clipped, by_kind[k].conservation);
  EXPECT_GT(all.pieces, 50000u);
  EXPECT_LT(all.piece, 1e-12);
  EXPECT_LT(all.clipped, 1e-12);
  EXPECT_LT(all.conservation, 1e-13);
}

TEST(OverlapReference, SphereBoxVolumeMatchesTheQuadrature) {
  // sphere_box_volume on 20,000 random boxes, each axis drawn as: both bounds random
  // (possibly beyond the sphere), a bound on the centre, a thin slab (1e-6 .. 1e-2 r), or
  // a bound at r (tangent) or 1e-9 r inside: tolerance 1e-12 of V_p, as above.
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double r = 0.8;
  const Vec3 c{0.1, -0.2, 0.05};
  double worst = 0;
  for (int t = 0; t < 20000; ++t) {
    Vec3 lo, hi;
    for (int a = 0; a < 3; ++a) {
      const double x0 = (2.4 * u(rng) - 1.2) * r, x1 = (2.4 * u(rng) - 1.2) * r;
      double l = std::min(x0, x1), h = std::max(x0, x1);
      switch (int(u(rng) * 5)) {
        case 1: (u(rng) < 0.5 ? l : h) = 0; break;
        case 2: h = l + r * std::pow(10.0, -6 + 4 * u(rng)); break;
        case 3: (u(rng) < 0.5 ? l : h) = (u(rng) < 0.5 ? -r : r); break;
        case 4: (u(rng) < 0.5 ? l : h) = (u(rng) < 0.5 ? -1 : 1) * r * (1 - 1e-9); break;
        default: break;
      }
      if (!(h > l)) std::swap(l, h);
      lo[a] = c[a] + l;
      hi[a] = c[a] + h;
    }
    const double got = sphere_box_volume(c, r, lo, hi), want = reference::sphere_box_volume(c, r, lo, hi);
    worst = std::max(worst, std::abs(got - want) / sphere(r));
  }
  std::printf("  sphere_box_volume, 20,000 boxes: worst |new - quadrature| %.2e of V_p\n", worst);
  EXPECT_LT(worst, 1e-12);
}

TEST(OverlapReference, PaperSceneTiming) {
  // 18,000 spheres, r = 0.3-1.07 h, on the 16^3 mesh of the paper's 37.4 mm box, one
  // thread: the exact table against the former per-cell quadrature (its pieces and
  // clipped parts only, so a lower bound on the former table). Printed; asserted only
  // loosely (new < old / 10) since the machine is shared. The pieces agree to 1e-12 V_p.
  omp_set_num_threads(1);
  const Box box{{-0.0187, -0.0187, 0.0}, {0.0187, 0.0187, 0.0374}};
  const StructuredMesh m({16, 16, 16}, box);
  const double h = m.nodes(0)[1] - m.nodes(0)[0];
  const auto p = scenes::random_cloud(box, h, 18000, 5);
  const Spheres s{p.x, p.y, p.z, p.r};
  using Clock = std::chrono::steady_clock;
  ParticleCells t;
  particle_cells(m, s, Weights::Exact, t);  // warm-up: allocations
  double best_new = 1e30;
  for (int rep = 0; rep < 3; ++rep) {
    const auto t0 = Clock::now();
    particle_cells(m, s, Weights::Exact, t);
    best_new = std::min(best_new, std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
  }
  std::vector<double> old(t.volume.size());
  const auto t0 = Clock::now();
  double clipped = 0;
  for (std::size_t q = 0; q < p.size(); ++q) {
    const Vec3 c{p.x[q], p.y[q], p.z[q]};
    for (std::size_t e = t.first[q]; e < t.first[q + 1]; ++e) {
      const Index3 ijk = m.ijk(t.cell[e]);
      Vec3 lo, hi;
      for (int a = 0; a < 3; ++a) lo[a] = m.nodes(a)[ijk[a]], hi[a] = m.nodes(a)[ijk[a] + 1];
      old[e] = reference::sphere_box_volume(c, p.r[q], lo, hi);
    }
    clipped += sphere(p.r[q]) - reference::sphere_box_volume(c, p.r[q], box.lo, box.hi);
  }
  const double old_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  double worst = 0;
  for (std::size_t q = 0; q < p.size(); ++q)
    for (std::size_t e = t.first[q]; e < t.first[q + 1]; ++e)
      worst = std::max(worst, std::abs(t.volume[e] - old[e]) / sphere(p.r[q]));
  std::printf("  18,000 spheres on 16^3, %zu entries (%.1f per sphere), one thread: closed form "
              "%.1f ms (best of 3), quadrature %.0f ms: %.0fx; worst piece difference %.2e of V_p, "
              "clipped %.3e vs %.3e\n", t.volume.size(), double(t.volume.size()) / double(p.size()),
              best_new, old_ms, old_ms / best_new, worst, t.clipped_total(), clipped);
  EXPECT_LT(worst, 1e-12);
  EXPECT_LT(best_new, old_ms / 10);
}
