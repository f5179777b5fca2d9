#pragma once
// Four 256-bit rows of four doubles to four columns, in place: the AVX2 kernels'
// particle-records-to-lanes step (pair_detect.cpp, pair_geometry.cpp) and its inverse
// (particle_records.cpp; a 4 x 4 transpose is its own inverse). Only moves: no rounding.
#include "grainlab/simd.hpp"

#if GRAINLAB_SIMD_DISPATCH
#include <immintrin.h>

namespace grainlab::detail {

GRAINLAB_TARGET_AVX2 inline void transpose4(__m256d& r0, __m256d& r1, __m256d& r2, __m256d& r3) {
  const __m256d t0 = _mm256_unpacklo_pd(r0, r1), t1 = _mm256_unpackhi_pd(r0, r1);
  const __m256d t2 = _mm256_unpacklo_pd(r2, r3), t3 = _mm256_unpackhi_pd(r2, r3);
  r0 = _mm256_permute2f128_pd(t0, t2, 0x20);
  r1 = _mm256_permute2f128_pd(t1, t3, 0x20);
  r2 = _mm256_permute2f128_pd(t0, t2, 0x31);
  r3 = _mm256_permute2f128_pd(t1, t3, 0x31);
}

}  // namespace grainlab::detail
#endif
