// The exact shortcuts of mesh::sphere_box_volume (a box in the sphere's bounding box but
// outside it, or wholly inside it), which the mesh's cells hit at every sphere's corners;
// the closed forms and the half-space expansion are tested in tests/servo/test_interior.cpp
// and against the former quadrature in test_overlap_reference.cpp.
#include <gtest/gtest.h>

#include <cmath>

#include "grainlab/mesh/sphere_box.hpp"

using grainlab::mesh::sphere_box_volume;

TEST(SphereBoxShortcuts, CornerBoxOutsideAndSmallBoxInside) {
  const double r = 1.0;
  const std::array<double, 3> c{0, 0, 0};
  // Corner box [0.6, 1]^3: inside the bounding box, nearest point at 0.6 sqrt(3) > r: 0.
  EXPECT_EQ(sphere_box_volume(c, r, {0.6, 0.6, 0.6}, {1, 1, 1}), 0.0);
  // Just inside that distance: a sliver, positive and tiny (the half-space expansion).
  const double d = 1 / std::sqrt(3.0) - 1e-3;
  const double v = sphere_box_volume(c, r, {d, d, d}, {1, 1, 1});
  EXPECT_GT(v, 0.0);
  EXPECT_LT(v, 1e-6);
  // A box whose farthest corner is inside the sphere: its own volume, exactly.
  EXPECT_EQ(sphere_box_volume(c, r, {-0.5, -0.25, 0.1}, {0.25, 0.5, 0.6}), 0.75 * 0.75 * 0.5);
  // Continuity at the inside shortcut: the box grown past the sphere by 1e-9 in its
  // corner loses only O(1e-9^1.5) of its volume (tolerance 1e-12 relative).
  const double e = 0.5;  // corner (e, e, sqrt(1 - 2 e^2)) on the sphere
  const double zc = std::sqrt(1 - 2 * e * e);
  const double inside = sphere_box_volume(c, r, {0, 0, 0}, {e, e, zc});
  const double past = sphere_box_volume(c, r, {0, 0, 0}, {e, e, zc + 1e-9});
  EXPECT_EQ(inside, e * e * zc);
  EXPECT_NEAR(past, inside + e * e * 1e-9, 1e-12 * inside);
}
