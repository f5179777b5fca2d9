#pragma once
// The exact volume of one sphere in every cell of a block of a rectilinear grid, from the
// closed-form half-space cuts of the unit ball (ball_halfspaces.hpp): the per-sphere kernel
// of Weights::Exact and of sphere_box_volume (docs/mesh.md "Solid volume fraction").
// Private to the mesh library.
#include <array>
#include <span>

namespace grainlab::mesh::detail {

// Volume of the sphere (centre c, radius r > 0) in each cell of the grid whose nodes along
// axis a are nodes[a] (increasing, at least 2): out[i + nx (j + ny k)], nx = nodes[0].size()
// - 1, ny likewise. A cell beyond the sphere gets exactly 0, a cell inside it exactly its
// volume; the others lie in [0, cell volume] and are accurate to round-off of the sphere's
// volume (tests/mesh/test_overlap_reference.cpp).
void sphere_grid_volumes(const std::array<double, 3>& c, double r,
                         const std::array<std::span<const double>, 3>& nodes, std::span<double> out);

}  // namespace grainlab::mesh::detail
