#pragma once
// The vector levels this CPU runs, from the baseline up: what the per-level kernel tests
// compare (grainlab/simd.hpp).
#include <vector>

#include "grainlab/simd.hpp"

namespace grainlab::testing {

inline std::vector<SimdLevel> supported_levels() {
  std::vector<SimdLevel> l{SimdLevel::baseline};
  if (simd_level_supported() >= SimdLevel::avx2) l.push_back(SimdLevel::avx2);
  if (simd_level_supported() >= SimdLevel::avx512) l.push_back(SimdLevel::avx512);
  return l;
}

}  // namespace grainlab::testing
