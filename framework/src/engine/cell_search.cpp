// The neighbour search's inner loop at each vector level (cell_search.hpp).
#include "cell_search.hpp"

#if GRAINLAB_SIMD_DISPATCH
#include <immintrin.h>
#endif

namespace grainlab::detail {

namespace {

// Branch-free: each particle of the run is written and kept only if it is a partner (the
// test per particle, b <= a then the distance, mispredicted about half the time).
std::size_t run_scalar(const CellColumns& c, std::uint32_t q0, std::uint32_t q1, double xa,
                       double ya, double za, double ra, double skin, std::uint32_t self,
                       std::uint32_t* __restrict out, std::size_t w) {
  const double *__restrict X = c.x, *__restrict Y = c.y, *__restrict Z = c.z, *__restrict R = c.r;
  const std::uint32_t* __restrict L = c.id;
  for (std::uint32_t q = q0; q < q1; ++q) {
    const double ex = xa - X[q], ey = ya - Y[q], ez = za - Z[q], cut = ra + R[q] + skin;
    const std::uint32_t b = L[q];
    out[w] = b;
    w += (ex * ex + ey * ey + ez * ez < cut * cut) & (b > self);
  }
  return w;
}

#if GRAINLAB_SIMD_DISPATCH
// Eight particles at a time; the hits are packed in order (vpcompressd) in a register,
// then stored with a mask (a compress straight to memory is microcoded and slow on Zen 4).
// The tail is masked: masked-off lanes are neither read nor written.
[[gnu::target("avx512f,avx512vl")]] std::size_t run_avx512(
    const CellColumns& c, std::uint32_t q0, std::uint32_t q1, double xa, double ya, double za,
    double ra, double skin, std::uint32_t self, std::uint32_t* out, std::size_t w) {
  const __m512d vx = _mm512_set1_pd(xa), vy = _mm512_set1_pd(ya), vz = _mm512_set1_pd(za);
  const __m512d vr = _mm512_set1_pd(ra), vs = _mm512_set1_pd(skin);
  const __m256i vself = _mm256_set1_epi32(static_cast<int>(self));
  for (std::uint32_t q = q0; q < q1; q += 8) {
    const __mmask8 live = q1 - q >= 8 ? __mmask8(0xff) : __mmask8((1u << (q1 - q)) - 1);
    const __m512d ex = _mm512_sub_pd(vx, _mm512_maskz_loadu_pd(live, c.x + q));
    const __m512d ey = _mm512_sub_pd(vy, _mm512_maskz_loadu_pd(live, c.y + q));
    const __m512d ez = _mm512_sub_pd(vz, _mm512_maskz_loadu_pd(live, c.z + q));
    const __m512d cut = _mm512_add_pd(_mm512_add_pd(vr, _mm512_maskz_loadu_pd(live, c.r + q)), vs);
    // (ex ex + ey ey) + ez ez, as the scalar loop rounds it
    const __m512d d2 = _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(ex, ex), _mm512_mul_pd(ey, ey)),
                                     _mm512_mul_pd(ez, ez));
    const __mmask8 near = _mm512_mask_cmp_pd_mask(live, d2, _mm512_mul_pd(cut, cut), _CMP_LT_OQ);
    const __m256i ids = _mm256_maskz_loadu_epi32(live, c.id + q);
    const __mmask8 keep = near & _mm256_cmpgt_epu32_mask(ids, vself);
    const unsigned hits = static_cast<unsigned>(__builtin_popcount(keep));
    _mm256_mask_storeu_epi32(out + w, __mmask8((1u << hits) - 1), _mm256_maskz_compress_epi32(keep, ids));
    w += hits;
  }
  return w;
}
#endif

}  // namespace

RunSearch run_search_for(SimdLevel level) {
#if GRAINLAB_SIMD_DISPATCH
  if (level == SimdLevel::avx512) return run_avx512;
#endif
  (void)level;
  return run_scalar;
}

}  // namespace grainlab::detail
