#pragma once
// The neighbour search's inner loop (neighbour_list.cpp): one run of particles in cell
// order tested against one particle, at the CPU's vector level (grainlab/simd.hpp). Every
// level lists the same partners in the same order: the test is the same arithmetic in
// each lane (no FMA), and the vector level keeps the run's order when it packs the hits.
#include <cstddef>
#include <cstdint>

#include "grainlab/simd.hpp"

namespace grainlab::detail {

// The particles in cell order: centres, radii and indices, one column each.
struct CellColumns {
  const double *x, *y, *z, *r;
  const std::uint32_t* id;
};

// Writes, from out[w] on, the indices b > self of the run [q0, q1) whose centre lies
// closer to (xa, ya, za) than (ra + r_b) + skin (rounded in that order, as the list always
// was); returns the new w. out must have room for every particle of the run.
using RunSearch = std::size_t (*)(const CellColumns& c, std::uint32_t q0, std::uint32_t q1,
                                  double xa, double ya, double za, double ra, double skin,
                                  std::uint32_t self, std::uint32_t* out, std::size_t w);

// The widest version for `level`: AVX-512 where the CPU has it, else the scalar loop
// (which also serves AVX2: without a compress instruction its packing did not pay).
RunSearch run_search_for(SimdLevel level);

}  // namespace grainlab::detail
