// Solid volume fraction (grainlab/mesh/particle_cells.hpp, fields.hpp): the exact overlap
// conserves the particles' volume (with the clipped part beyond the walls accounted) and
// changes continuously as a particle crosses a face; the centroid method jumps.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "grainlab/mesh/fields.hpp"
#include "grainlab/mesh/sphere_box.hpp"
#include "packing.hpp"

using namespace grainlab;
using namespace grainlab::mesh;

namespace {

constexpr double kPi = std::numbers::pi;
double sphere(double r) { return 4.0 / 3.0 * kPi * r * r * r; }
const Box kBox{{-0.0187, -0.0187, 0.0}, {0.0187, 0.0187, 0.0374}};  // 16 cells of 2.34 mm

double sum(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return s;
}

struct Sweep {
  double jump = 0;         // largest change of any cell's solid fraction between steps
  double conservation = 0; // worst |sum V_s + clipped - V_p| / V_p over the sweep
};

// One sphere of radius r swept along x from x0 to x1 in `steps` steps, y and z off-centre
// so that it is cut by faces on all three axes.
Sweep sweep(const StructuredMesh& m, Weights method, double r, double x0, double x1, int steps) {
  const double y = m.nodes(1)[8] + 0.3 * r, z = m.nodes(2)[5] - 0.45 * r;
  std::vector<double> prev, ap(m.cells());
  Sweep out;
  ParticleCells pc;
  for (int s = 0; s <= steps; ++s) {
    const double x = x0 + (x1 - x0) * s / steps;
    const double px[1] = {x}, py[1] = {y}, pz[1] = {z}, pr[1] = {r};
    particle_cells(m, Spheres{px, py, pz, pr}, method, pc);
    solid_fraction(m, pc, ap);
    double vs = 0;
    for (std::size_t c = 0; c < m.cells(); ++c) vs += ap[c] * m.volumes()[c];
    out.conservation = std::max(out.conservation, std::abs(vs + pc.clipped_total() - sphere(r)) / sphere(r));
    if (!prev.empty())
      for (std::size_t c = 0; c < m.cells(); ++c) out.jump = std::max(out.jump, std::abs(ap[c] - prev[c]));
    prev = ap;
  }
  return out;
}

}  // namespace

TEST(VoidFraction, ExactIsContinuousAcrossFacesCentroidJumps) {
  // A sphere of radius 1.07 h (twice the paper's largest grain, 2.5 mm in 2.34 mm cells:
  // it spans up to 4 cells per axis) swept over three cells along x, through the wall-adjacent cell and 10 % of r beyond the
  // lower x wall. Exact: between steps dx a cell's solid volume changes by at most dx
  // times its cross-section h^2, so |da_p| <= dx / h; halving dx halves the largest jump
  // (Lipschitz: no jump at any face). Tolerance: the bound itself (+1e-12 for round-off).
  // Centroid: the whole sphere changes cell, da_p = V_p / V_cell (5.1 for r = 1.07 h).
  StructuredMesh m({16, 16, 16}, kBox);
  const double h = m.nodes(0)[1] - m.nodes(0)[0], r = 1.07 * h;
  const double x0 = kBox.lo[0] + 0.9 * r, x1 = kBox.lo[0] + 3 * h;
  const Sweep fine = sweep(m, Weights::Exact, r, x0, x1, 4000);
  const Sweep finer = sweep(m, Weights::Exact, r, x0, x1, 8000);
  const Sweep cen = sweep(m, Weights::Centroid, r, x0, x1, 4000);
  const double dx = (x1 - x0) / 4000;
  std::printf("  sweep of r = 1.07 h over %.3g h in 4000 steps (dx = %.2e h): exact largest jump %.6e "
              "(bound dx/h = %.6e, reached where the sphere covers a cell's cross-section), at dx/2 %.3e (ratio %.3f); centroid largest jump %.4f "
              "(V_p/V_cell = %.4f); conservation exact %.2e, centroid %.2e\n",
              (x1 - x0) / h, dx / h, fine.jump, dx / h, finer.jump, fine.jump / finer.jump, cen.jump,
              sphere(r) / (h * h * h), fine.conservation, cen.conservation);
  EXPECT_LE(fine.jump, dx / h + 1e-12);
  EXPECT_NEAR(fine.jump / finer.jump, 2.0, 0.02);
  EXPECT_NEAR(cen.jump, sphere(r) / (h * h * h), 1e-12);
  EXPECT_LT(fine.conservation, 1e-13);
  EXPECT_LT(finer.conservation, 1e-13);
  EXPECT_LT(cen.conservation, 1e-15);
}

TEST(VoidFraction, ClippedPartBeyondTheWall) {
  // A sphere whose centre is d inside the lower z wall: the clipped part is the cap of
  // height r - d (closed form); the cells hold the rest. A centre beyond the wall (d < 0)
  // too. Tolerance 1e-13 of V_p (the pieces are at round-off of V_p; summed over
  // ~30 cells).
  StructuredMesh m({16, 16, 16}, kBox);
  const double h = m.nodes(0)[1] - m.nodes(0)[0], r = 1.07 * h;
  double worst_cap = 0, worst_sum = 0;
  for (double d : {0.95 * r, 0.5 * r, 0.0, -0.3 * r}) {
    const double px[1] = {0.3 * h}, py[1] = {-1.7 * h}, pz[1] = {kBox.lo[2] + d}, pr[1] = {r};
    const ParticleCells pc = particle_cells(m, Spheres{px, py, pz, pr}, Weights::Exact);
    const double hc = r - d, cap = kPi * hc * hc * (3 * r - hc) / 3;
    std::vector<double> vs(m.cells());
    solid_volume(m, pc, vs);
    worst_cap = std::max(worst_cap, std::abs(pc.clipped[0] - cap) / sphere(r));
    worst_sum = std::max(worst_sum, std::abs(sum(vs) - (sphere(r) - cap)) / sphere(r));
    double w = 0;
    for (double x : pc.weight) w += x;
    EXPECT_NEAR(w, 1.0, 1e-14);
  }
  std::printf("  clipped cap: worst error %.2e of V_p; cells' sum vs V_p - cap %.2e\n", worst_cap, worst_sum);
  EXPECT_LT(worst_cap, 1e-13);
  EXPECT_LT(worst_sum, 1e-13);
}

TEST(VoidFraction, WhollyBeyondAWallKeepsItsForceInTheBoundaryCell) {
  // No volume inside: all clipped, weight 1 in the boundary cell of its centre.
  StructuredMesh m({4, 4, 4}, kBox);
  const double px[1] = {kBox.hi[0] + 0.01}, py[1] = {0.0}, pz[1] = {0.02}, pr[1] = {0.001};
  const ParticleCells pc = particle_cells(m, Spheres{px, py, pz, pr}, Weights::Exact);
  EXPECT_EQ(pc.inside[0], 0.0);
  EXPECT_DOUBLE_EQ(pc.clipped[0], sphere(0.001));
  const double f[1] = {2.0}, zero[1] = {0.0};
  std::vector<double> rx(m.cells()), ry(m.cells()), rz(m.cells());
  distribute(m, pc, f, zero, zero, rx, ry, rz);
  const std::size_t home = m.locate({px[0], py[0], pz[0]});
  EXPECT_DOUBLE_EQ(rx[home] * m.volumes()[home], 2.0);
}

TEST(VoidFraction, RandomPackingConservesVolume) {
  // 400 non-overlapping spheres, radii 0.3-1.07 h, some cut by the walls, on the paper's
  // 16^3 mesh. Sum over cells of V_s plus the clipped parts against the spheres' volume:
  // 1e-13 relative (sum of ~10^4 pieces at round-off each). Per particle: inside + clipped
  // = V_p to 1e-13 of V_p; a sphere not touching a wall clips exactly 0. Every cell's
  // fraction within [0, 1] (+1e-12): the spheres do not overlap. Centroid: the cells hold
  // the whole volume (no clipping), 1e-14.
  StructuredMesh m({16, 16, 16}, kBox);
  const double h = m.nodes(0)[1] - m.nodes(0)[0];
  const auto p = scenes::random_packing(kBox, h, 400, 3);
  const Spheres s{p.x, p.y, p.z, p.r};
  double vp = 0;
  for (double r : p.r) vp += sphere(r);
  const ParticleCells ex = particle_cells(m, s, Weights::Exact);
  const ParticleCells ce = particle_cells(m, s, Weights::Centroid);
  std::vector<double> vs(m.cells()), ap(m.cells()), vc(m.cells());
  solid_volume(m, ex, vs);
  solid_fraction(m, ex, ap);
  solid_volume(m, ce, vc);
  double worst_p = 0, max_ap = 0;
  std::size_t cut = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    worst_p = std::max(worst_p, std::abs(ex.inside[i] + ex.clipped[i] - sphere(p.r[i])) / sphere(p.r[i]));
    bool touches = false;
    const double c[3] = {p.x[i], p.y[i], p.z[i]};
    for (int a = 0; a < 3; ++a) touches = touches || c[a] - p.r[i] < kBox.lo[a] || c[a] + p.r[i] > kBox.hi[a];
    if (!touches) EXPECT_EQ(ex.clipped[i], 0.0);
    cut += touches;
  }
  for (double a : ap) max_ap = std::max(max_ap, a);
  const double total = std::abs(sum(vs) + ex.clipped_total() - vp) / vp;
  const double total_c = std::abs(sum(vc) - vp) / vp;
  std::printf("  packing: %zu spheres (%zu cut by walls, clipped %.3e of the solid), %zu entries; "
              "sum V_s + clipped vs V_p %.2e; per particle worst %.2e; max a_p %.3f; centroid %.2e\n",
              p.size(), cut, ex.clipped_total() / vp, ex.cell.size(), total, worst_p, max_ap, total_c);
  EXPECT_GT(cut, 0u);
  EXPECT_LT(total, 1e-13);
  EXPECT_LT(worst_p, 1e-13);
  EXPECT_LE(max_ap, 1 + 1e-12);
  EXPECT_LT(total_c, 1e-14);
  double solid_frac = 0;  // the mean solid fraction is the packing's
  for (std::size_t c = 0; c < m.cells(); ++c) solid_frac += ap[c] * m.volumes()[c];
  const double V = (kBox.hi[0] - kBox.lo[0]) * (kBox.hi[1] - kBox.lo[1]) * (kBox.hi[2] - kBox.lo[2]);
  EXPECT_NEAR(solid_frac / V, (vp - ex.clipped_total()) / V, 1e-13);
}

TEST(VoidFraction, MovingMeshKeepsTheSolidVolume) {
  // The same packing on a mesh compressed on x and extended on y (the particles fixed, the
  // walls moved 1 % of the box inward / outward). The clipped part changes with the walls;
  // sum V_s + clipped stays the spheres' volume (1e-13).
  StructuredMesh m({16, 16, 16}, kBox);
  const double h = m.nodes(0)[1] - m.nodes(0)[0];
  const auto p = scenes::random_packing(kBox, h, 300, 8);
  Box b = kBox;
  b.lo[0] += 0.01 * (kBox.hi[0] - kBox.lo[0]);
  b.hi[1] += 0.02 * (kBox.hi[1] - kBox.lo[1]);
  m.move_to(b);
  const ParticleCells ex = particle_cells(m, Spheres{p.x, p.y, p.z, p.r}, Weights::Exact);
  std::vector<double> vs(m.cells());
  solid_volume(m, ex, vs);
  double vp = 0;
  for (double r : p.r) vp += sphere(r);
  const double err = std::abs(sum(vs) + ex.clipped_total() - vp) / vp;
  std::printf("  moved mesh: clipped %.3e of the solid; conservation %.2e\n", ex.clipped_total() / vp, err);
  EXPECT_LT(err, 1e-13);
}

TEST(VoidFraction, RateOfTheSolidFractionFromTwoStates) {
  // A sphere (r = 1.07 h) moving at v along x across a face; the rate from two states dt
  // apart against the exact derivative at the midpoint,
  //     d V_s(c) / dt = v (S(x_lo - X) - S(x_hi - X)),
  // S(u) = the sphere's cross-section at offset u within the cell's y-z rectangle
  // (disc_rectangle_area). A backward difference is a central one about the midpoint:
  // error O(dt^2) where the cross-section is smooth, O(dt^1.5) where the disc's edge passes a
  // side of the rectangle (S' has a square-root there): v dt = 1e-5 h gives ~3e-8;
  // round-off of the difference ~1e-16 / 1e-5. Tolerance 1e-6 of the largest rate.
  StructuredMesh m({16, 16, 16}, kBox);
  const double h = m.nodes(0)[1] - m.nodes(0)[0], r = 1.07 * h, v = 0.05, dt = 1e-5 * h / v;
  const double y = m.nodes(1)[8] + 0.3 * r, z = m.nodes(2)[5] - 0.45 * r;
  double worst = 0, largest = 0;
  std::vector<double> a0(m.cells()), a1(m.cells()), rate(m.cells());
  for (double X0 : {m.nodes(0)[7] - 0.2 * h, m.nodes(0)[7] + 0.01 * h, m.nodes(0)[8] + 0.5 * r}) {
    const double pr[1] = {r}, py[1] = {y}, pz[1] = {z}, x0[1] = {X0}, x1[1] = {X0 + v * dt};
    solid_fraction(m, particle_cells(m, Spheres{x0, py, pz, pr}, Weights::Exact), a0);
    solid_fraction(m, particle_cells(m, Spheres{x1, py, pz, pr}, Weights::Exact), a1);
    solid_fraction_rate(a0, a1, dt, rate);
    const double X = X0 + 0.5 * v * dt;
    for (std::size_t c = 0; c < m.cells(); ++c) {
      const Index3 t = m.ijk(c);
      auto S = [&](double u) {
        if (std::abs(u) >= r) return 0.0;
        return disc_rectangle_area(std::sqrt(r * r - u * u), m.nodes(1)[t[1]] - y, m.nodes(1)[t[1] + 1] - y,
                                   m.nodes(2)[t[2]] - z, m.nodes(2)[t[2] + 1] - z);
      };
      const double want = v * (S(m.nodes(0)[t[0]] - X) - S(m.nodes(0)[t[0] + 1] - X)) / m.volumes()[c];
      largest = std::max(largest, std::abs(want));
      worst = std::max(worst, std::abs(rate[c] - want));
    }
  }
  std::printf("  solid fraction rate: worst error %.2e of the largest rate %.3e 1/s\n", worst / largest, largest);
  EXPECT_GT(largest, 0.0);
  EXPECT_LT(worst, 1e-6 * largest);
}
