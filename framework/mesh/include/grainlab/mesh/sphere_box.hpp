#pragma once
// The exact volume of a sphere inside an axis-aligned box: the building block of the exact
// solid volume fraction (docs/mesh.md "Solid volume fraction") and of the servos' interior
// measurement (docs/servos.md "Interior measurement"). One implementation for both.
#include <array>

namespace grainlab::mesh {

// Exact volume of the sphere (centre c, radius r) intersected with the axis-aligned box
// [lo, hi] (any box, also thinner than the sphere; empty box: 0). Closed forms where the
// sphere is inside, outside or cut along one axis only (cap, slab); otherwise the box's
// indicator expanded, by the mirror symmetry, into closed-form volumes of the ball cut by
// one, two or three half-spaces (no quadrature): round-off accuracy.
double sphere_box_volume(const std::array<double, 3>& c, double r, const std::array<double, 3>& lo,
                         const std::array<double, 3>& hi);

// Area of the disc (centre origin, radius rho) intersected with [x0, x1] x [y0, y1].
double disc_rectangle_area(double rho, double x0, double x1, double y0, double y1);

}  // namespace grainlab::mesh
