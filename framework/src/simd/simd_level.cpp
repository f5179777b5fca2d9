// Which vector level the hot loops run at (grainlab/simd.hpp).
#include "grainlab/simd.hpp"

#include <cstdlib>
#include <string>

#include "grainlab/errors.hpp"

namespace grainlab {

const char* simd_name(SimdLevel level) {
  switch (level) {
    case SimdLevel::avx512: return "avx512";
    case SimdLevel::avx2: return "avx2";
    default: return "baseline";
  }
}

SimdLevel simd_level_supported() {
#if GRAINLAB_SIMD_DISPATCH
  __builtin_cpu_init();
  // the ISA levels' feature sets (x86-64 psABI); libgcc also checks that the OS saves
  // the wider registers
  const bool v3 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") &&
                  __builtin_cpu_supports("bmi") && __builtin_cpu_supports("bmi2");
  const bool v4 = v3 && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
                  __builtin_cpu_supports("avx512cd") && __builtin_cpu_supports("avx512dq") &&
                  __builtin_cpu_supports("avx512vl");
  return v4 ? SimdLevel::avx512 : v3 ? SimdLevel::avx2 : SimdLevel::baseline;
#else
  return SimdLevel::baseline;
#endif
}

SimdLevel simd_level() {
  const SimdLevel best = simd_level_supported();
  const char* want = std::getenv("GRAINLAB_SIMD");
  if (!want || !*want) return best;
  const std::string w = want;
  SimdLevel asked;
  if (w == "baseline") asked = SimdLevel::baseline;
  else if (w == "avx2") asked = SimdLevel::avx2;
  else if (w == "avx512") asked = SimdLevel::avx512;
  else
    throw InputError("GRAINLAB_SIMD=" + w + ": unknown level; use baseline, avx2 or avx512, or unset it");
  if (int(asked) > int(best))
    throw InputError(std::string("GRAINLAB_SIMD=") + w + ": this CPU's best is " + simd_name(best) +
                     "; ask for that or less, or unset it");
  return asked;
}

}  // namespace grainlab
