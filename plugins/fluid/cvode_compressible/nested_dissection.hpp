#pragma once
// Geometric nested dissection of a structured grid (George 1973): halve the longest side,
// order both halves recursively, the separating plane last. For KLU on the 3D 7-point
// stencil it fills far less than AMD (each separator couples only the cells beside it).
#include <cstdint>
#include <vector>

#include "grainlab/mesh/structured_mesh.hpp"

namespace grainlab::fluid {

// perm[k] = the cell eliminated k-th.
std::vector<std::int64_t> nested_dissection(const mesh::StructuredMesh& m);

}  // namespace grainlab::fluid
