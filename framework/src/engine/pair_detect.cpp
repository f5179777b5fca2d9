// The force pass's contact test at each vector level (pair_detect.hpp).
#include "pair_detect.hpp"

#include <array>

#include "transpose4.hpp"

#if GRAINLAB_SIMD_DISPATCH
#include <immintrin.h>
#endif

namespace grainlab::detail {

namespace {

// The test's verdict t on candidate k: listed (T[w] written always, kept only if t: no
// branch depends on the test) and, on a separation, its slot cleared (rare, so that
// branch is predicted).
inline std::uint32_t keep(std::uint32_t k, bool t, std::uint32_t w, std::uint32_t* __restrict slot,
                          std::uint32_t* __restrict T) {
  T[w] = k;
  const std::uint32_t kept = slot[k] & (0u - std::uint32_t(t));
  if (kept != slot[k]) slot[k] = kept;
  return w + t;
}

inline bool touches(const double* __restrict X, std::uint32_t i, std::uint32_t j) {
  const double* A = X + 4 * std::size_t(i);
  const double* B = X + 4 * std::size_t(j);
  const double ex = A[0] - B[0], ey = A[1] - B[1], ez = A[2] - B[2], sum = A[3] + B[3];
  return ex * ex + ey * ey + ez * ez < sum * sum;
}

std::uint32_t detect_scalar(std::uint32_t k0, std::uint32_t k1, const double* __restrict X,
                            const std::uint32_t* __restrict CI, const std::uint32_t* __restrict CJ,
                            std::uint32_t* __restrict slot, std::uint32_t* __restrict T) {
  std::uint32_t w = k0;
  for (std::uint32_t k = k0; k < k1; ++k) w = keep(k, touches(X, CI[k], CJ[k]), w, slot, T);
  return w - k0;
}

#if GRAINLAB_SIMD_DISPATCH
// Four candidates at a time: each particle's (x, y, z, r) is one 256-bit load, so a
// candidate costs two loads instead of eight. Per candidate, a - b with b's r negated
// gives (ex, ey, ez, r_i + r_j) (a - (-b) is a + b, exactly); squared, the four candidates'
// vectors are transposed so that the sum (ex ex + ey ey) + ez ez is lane-parallel and
// rounded as the scalar loop rounds it. The touching ones are packed in order by a byte
// shuffle (kPack) and stored at once; the slots are compared four at a time, and a
// separation (rare) clears its slot one by one.
GRAINLAB_TARGET_AVX2 inline __m256d squared(const double* __restrict X, std::uint32_t i,
                                             std::uint32_t j) {
  const __m256d flip = _mm256_set_pd(-0.0, 0.0, 0.0, 0.0);  // lane 3 (r) only
  const __m256d a = _mm256_loadu_pd(X + 4 * std::size_t(i));
  const __m256d b = _mm256_xor_pd(_mm256_loadu_pd(X + 4 * std::size_t(j)), flip);
  const __m256d d = _mm256_sub_pd(a, b);
  return _mm256_mul_pd(d, d);
}

// kPack[m]: the byte shuffle that moves the 32-bit lanes set in m to the front, in order
// (AVX2 has no compress instruction).
alignas(16) constexpr auto kPack = [] {
  std::array<std::array<std::uint8_t, 16>, 16> p{};
  for (unsigned m = 0; m < 16; ++m) {
    unsigned at = 0;
    for (unsigned l = 0; l < 4; ++l)
      if (m >> l & 1u) {
        for (unsigned b = 0; b < 4; ++b) p[m][4 * at + b] = std::uint8_t(4 * l + b);
        ++at;
      }
    for (; at < 4; ++at)
      for (unsigned b = 0; b < 4; ++b) p[m][4 * at + b] = 0x80;  // zero
  }
  return p;
}();

// The verdicts on candidates k..k+3 as four bits (bit l: candidate k + l touches).
GRAINLAB_TARGET_AVX2 inline unsigned touching4(const double* __restrict X,
                                               const std::uint32_t* __restrict CI,
                                               const std::uint32_t* __restrict CJ, std::uint32_t k) {
  // rows (ex^2, ey^2, ez^2, (r_i + r_j)^2) per candidate, then columns
  __m256d x2 = squared(X, CI[k], CJ[k]), y2 = squared(X, CI[k + 1], CJ[k + 1]);
  __m256d z2 = squared(X, CI[k + 2], CJ[k + 2]), r2 = squared(X, CI[k + 3], CJ[k + 3]);
  transpose4(x2, y2, z2, r2);
  const __m256d d2 = _mm256_add_pd(_mm256_add_pd(x2, y2), z2);
  return unsigned(_mm256_movemask_pd(_mm256_cmp_pd(d2, r2, _CMP_LT_OQ)));
}

// Clears the slots of candidates k..k+3 that held a contact and no longer touch (t: the
// verdicts); compared four at a time, cleared one by one (rare).
GRAINLAB_TARGET_AVX2 inline void clear_separated(std::uint32_t* __restrict slot, std::uint32_t k,
                                                 unsigned t) {
  const __m128i old = _mm_loadu_si128(reinterpret_cast<const __m128i*>(slot + k));
  const unsigned empty = unsigned(_mm_movemask_ps(_mm_castsi128_ps(_mm_cmpeq_epi32(old, _mm_setzero_si128()))));
  if (const unsigned separated = 0xfu & ~empty & ~t)
    for (int l = 0; l < 4; ++l)
      if (separated >> l & 1) slot[k + l] = 0;
}

GRAINLAB_TARGET_AVX2 std::uint32_t detect_avx2(std::uint32_t k0, std::uint32_t k1,
                                               const double* __restrict X,
                                               const std::uint32_t* __restrict CI,
                                               const std::uint32_t* __restrict CJ,
                                               std::uint32_t* __restrict slot,
                                               std::uint32_t* __restrict T) {
  std::uint32_t w = k0, k = k0;
  const __m128i lanes = _mm_setr_epi32(0, 1, 2, 3);
  for (; k + 4 <= k1; k += 4) {
    const unsigned t = touching4(X, CI, CJ, k);
    const __m128i ks = _mm_add_epi32(_mm_set1_epi32(static_cast<int>(k)), lanes);
    const __m128i pack = _mm_load_si128(reinterpret_cast<const __m128i*>(kPack[t].data()));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(T + w), _mm_shuffle_epi8(ks, pack));
    w += static_cast<std::uint32_t>(__builtin_popcount(t));
    clear_separated(slot, k, t);
  }
  for (; k < k1; ++k) w = keep(k, touches(X, CI[k], CJ[k]), w, slot, T);
  return w - k0;
}

// As detect_avx2, with the touching candidates packed by vpcompressd.
GRAINLAB_TARGET_AVX512 std::uint32_t detect_avx512(std::uint32_t k0, std::uint32_t k1,
                                                   const double* __restrict X,
                                                   const std::uint32_t* __restrict CI,
                                                   const std::uint32_t* __restrict CJ,
                                                   std::uint32_t* __restrict slot,
                                                   std::uint32_t* __restrict T) {
  std::uint32_t w = k0, k = k0;
  const __m128i lanes = _mm_setr_epi32(0, 1, 2, 3);
  for (; k + 4 <= k1; k += 4) {
    const unsigned t = touching4(X, CI, CJ, k);
    const __m128i ks = _mm_add_epi32(_mm_set1_epi32(static_cast<int>(k)), lanes);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(T + w), _mm_maskz_compress_epi32(__mmask8(t), ks));
    w += static_cast<std::uint32_t>(__builtin_popcount(t));
    clear_separated(slot, k, t);
  }
  for (; k < k1; ++k) w = keep(k, touches(X, CI[k], CJ[k]), w, slot, T);
  return w - k0;
}
#endif

}  // namespace

DetectPairs detect_pairs_for(SimdLevel level) {
#if GRAINLAB_SIMD_DISPATCH
  if (level == SimdLevel::avx512) return detect_avx512;
  if (level == SimdLevel::avx2) return detect_avx2;
#endif
  (void)level;
  return detect_scalar;
}

}  // namespace grainlab::detail
