#pragma once
// The force pass's contact test (force_pass.cpp): Verlet candidates against
// |x_i - x_j|^2 < (r_i + r_j)^2, at the CPU's vector level (grainlab/simd.hpp). Every
// level lists the same pairs in the same order and clears the same slots: the test is
// the same arithmetic in each lane ((ex ex + ey ey) + ez ez, no FMA).
#include <cstdint>

#include "grainlab/simd.hpp"

namespace grainlab::detail {

// Lists the candidates [k0, k1) that touch into T (from T[k0] on: T[k0 + m] is the m-th
// touching one) and returns how many. X holds x, y, z, r per particle; CI, CJ the
// candidates' particles. A pair that separates loses its history: its slot becomes 0,
// stored only then (a store of the same value would still take the line from a thread
// that read it: the next thread's gather reads these slots).
using DetectPairs = std::uint32_t (*)(std::uint32_t k0, std::uint32_t k1, const double* X,
                                      const std::uint32_t* CI, const std::uint32_t* CJ,
                                      std::uint32_t* slot, std::uint32_t* T);

// The widest version for `level`: four candidates at a time from AVX2 on, else the
// scalar loop.
DetectPairs detect_pairs_for(SimdLevel level);

}  // namespace grainlab::detail
