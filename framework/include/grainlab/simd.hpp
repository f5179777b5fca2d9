#pragma once
// Vector width chosen at run time, so one binary serves every x86-64 machine: a hot loop
// is compiled once per level (GRAINLAB_TARGET_* on a thin entry point that inlines the
// loop's body) and the caller picks the entry point for simd_level().
//
// All levels give the same bits: the build turns off the contraction of a * b + c into
// FMA (-ffp-contract=off), and what the loops use (+, -, *, /, sqrt, selects) is rounded
// the same in every lane of every width. Kernels.EveryVectorLevelGivesTheSameBits
// (tests/contact/test_kernels.cpp), CellSearch.EveryLevelListsTheDefinitionsPartnersInOrder
// (tests/engine/test_cell_search.cpp), the PairDetect tests (tests/engine/test_pair_detect.cpp)
// and Engine.ResultsDoNotDependOnTheVectorLevel (tests/engine/test_engine.cpp) check it.

namespace grainlab {

enum class SimdLevel { baseline = 0, avx2 = 1, avx512 = 2 };

// The best level this CPU (and its OS) supports, or the one GRAINLAB_SIMD asks for
// (baseline, avx2, avx512). Asking for more than the CPU has is an error, named.
SimdLevel simd_level();
SimdLevel simd_level_supported();  // the CPU's best, ignoring GRAINLAB_SIMD
const char* simd_name(SimdLevel level);

}  // namespace grainlab

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
// x86-64-v3: AVX2 (4 doubles); x86-64-v4: AVX-512 (8 doubles, full width where the CPU
// has 512-bit units). FMA comes with both, unused (see above).
#define GRAINLAB_TARGET_AVX2 [[gnu::target("arch=x86-64-v3")]]
#define GRAINLAB_TARGET_AVX512 [[gnu::target("arch=x86-64-v4,prefer-vector-width=512")]]
#define GRAINLAB_SIMD_DISPATCH 1
#else
#define GRAINLAB_TARGET_AVX2
#define GRAINLAB_TARGET_AVX512
#define GRAINLAB_SIMD_DISPATCH 0
#endif
