// The force pass's contact geometry at each vector level (pair_geometry.hpp).
#include "pair_geometry.hpp"

#include "transpose4.hpp"

#include <algorithm>
#include <cmath>

#if GRAINLAB_SIMD_DISPATCH
#include <immintrin.h>
#endif

namespace grainlab::detail {

namespace {

// Contact q from candidate k; returns its overlap / min(r_i, r_j). The one definition
// the vector loops follow lane by lane.
inline double one_contact(const PairSources& in, ContactSet& s, std::uint32_t q) {
  const std::uint32_t k = in.touch[q], a = in.ci[k], b = in.cj[k];
  const double* XA = in.xr + 4 * std::size_t(a);
  const double* XB = in.xr + 4 * std::size_t(b);
  const double* A = in.pk + 8 * std::size_t(a);
  const double* B = in.pk + 8 * std::size_t(b);
  const double ex = XA[0] - XB[0], ey = XA[1] - XB[1], ez = XA[2] - XB[2];
  const double ra = XA[3], rb = XB[3], sum = ra + rb;
  const double r = std::sqrt(ex * ex + ey * ey + ez * ez), inv = 1.0 / r;
  const double nx = ex * inv, ny = ey * inv, nz = ez * inv;
  const double ov = sum - r;
  s.i[q] = a; s.j[q] = b; s.pair_type[q] = in.type[k];
  s.overlap[q] = ov;
  s.nx[q] = nx; s.ny[q] = ny; s.nz[q] = nz;
  s.reff[q] = ra * rb / sum;
  s.meff[q] = A[3] * B[3] / (A[3] + B[3]);
  // v_c = v_a - v_b - (R_a w_a + R_b w_b) x n
  const double cx = ra * A[4] + rb * B[4];
  const double cy = ra * A[5] + rb * B[5];
  const double cz = ra * A[6] + rb * B[6];
  s.vx[q] = A[0] - B[0] - (cy * nz - cz * ny);
  s.vy[q] = A[1] - B[1] - (cz * nx - cx * nz);
  s.vz[q] = A[2] - B[2] - (cx * ny - cy * nx);
  s.wrx[q] = A[4] - B[4];
  s.wry[q] = A[5] - B[5];
  s.wrz[q] = A[6] - B[6];
  s.fn[q] = s.ftx[q] = s.fty[q] = s.ftz[q] = s.mx[q] = s.my[q] = s.mz[q] = s.kn[q] = 0;  // outputs
  in.src[q] = in.slot[k];  // where its history was (0: a new contact)
  in.slot[k] = q + 1;
  return ov / std::min(ra, rb);
}

double geometry_scalar(const PairSources& in, ContactSet& s, std::uint32_t q0, std::uint32_t q1) {
  double worst = 0;
  for (std::uint32_t q = q0; q < q1; ++q) worst = std::max(worst, one_contact(in, s, q));
  return worst;
}

#if GRAINLAB_SIMD_DISPATCH
// 4 doubles at p + stride * id[l] for lanes l, as columns c0..c3
GRAINLAB_TARGET_AVX2 inline void columns(const double* p, std::size_t stride, const std::uint32_t* id,
                                         __m256d& c0, __m256d& c1, __m256d& c2, __m256d& c3) {
  c0 = _mm256_loadu_pd(p + stride * id[0]);
  c1 = _mm256_loadu_pd(p + stride * id[1]);
  c2 = _mm256_loadu_pd(p + stride * id[2]);
  c3 = _mm256_loadu_pd(p + stride * id[3]);
  transpose4(c0, c1, c2, c3);
}

// Four contacts at a time: each particle's x, y, z, r and its v, m and w are two 256-bit
// loads each, transposed into one lane per contact; the contact set's columns are then
// written four places at once.
GRAINLAB_TARGET_AVX2 double geometry_avx2(const PairSources& in, ContactSet& s, std::uint32_t q0,
                                          std::uint32_t q1) {
  const __m256d one = _mm256_set1_pd(1.0), zero = _mm256_setzero_pd();
  __m256d worst4 = zero;
  std::uint32_t q = q0;
  for (; q + 4 <= q1; q += 4) {
    std::uint32_t a[4], b[4];
    for (int l = 0; l < 4; ++l) {
      const std::uint32_t k = in.touch[q + l];
      a[l] = in.ci[k];
      b[l] = in.cj[k];
      s.i[q + l] = a[l]; s.j[q + l] = b[l]; s.pair_type[q + l] = in.type[k];
      in.src[q + l] = in.slot[k];
      in.slot[k] = q + l + 1;
    }
    __m256d xa, ya, za, ra, xb, yb, zb, rb;
    columns(in.xr, 4, a, xa, ya, za, ra);
    columns(in.xr, 4, b, xb, yb, zb, rb);
    __m256d vxa, vya, vza, ma, vxb, vyb, vzb, mb, wxa, wya, wza, pad, wxb, wyb, wzb;
    columns(in.pk, 8, a, vxa, vya, vza, ma);
    columns(in.pk, 8, b, vxb, vyb, vzb, mb);
    columns(in.pk + 4, 8, a, wxa, wya, wza, pad);
    columns(in.pk + 4, 8, b, wxb, wyb, wzb, pad);
    const __m256d ex = _mm256_sub_pd(xa, xb), ey = _mm256_sub_pd(ya, yb), ez = _mm256_sub_pd(za, zb);
    const __m256d sum = _mm256_add_pd(ra, rb);
    const __m256d r = _mm256_sqrt_pd(_mm256_add_pd(
        _mm256_add_pd(_mm256_mul_pd(ex, ex), _mm256_mul_pd(ey, ey)), _mm256_mul_pd(ez, ez)));
    const __m256d inv = _mm256_div_pd(one, r);
    const __m256d nx = _mm256_mul_pd(ex, inv), ny = _mm256_mul_pd(ey, inv), nz = _mm256_mul_pd(ez, inv);
    const __m256d ov = _mm256_sub_pd(sum, r);
    // std::max(worst, x) keeps worst when x is NaN, as max_pd(x, worst) does; std::min(ra,
    // rb) is (rb < ra ? rb : ra), min_pd(rb, ra)
    worst4 = _mm256_max_pd(_mm256_div_pd(ov, _mm256_min_pd(rb, ra)), worst4);
    _mm256_storeu_pd(s.overlap + q, ov);
    _mm256_storeu_pd(s.nx + q, nx);
    _mm256_storeu_pd(s.ny + q, ny);
    _mm256_storeu_pd(s.nz + q, nz);
    _mm256_storeu_pd(s.reff + q, _mm256_div_pd(_mm256_mul_pd(ra, rb), sum));
    _mm256_storeu_pd(s.meff + q, _mm256_div_pd(_mm256_mul_pd(ma, mb), _mm256_add_pd(ma, mb)));
    const __m256d cx = _mm256_add_pd(_mm256_mul_pd(ra, wxa), _mm256_mul_pd(rb, wxb));
    const __m256d cy = _mm256_add_pd(_mm256_mul_pd(ra, wya), _mm256_mul_pd(rb, wyb));
    const __m256d cz = _mm256_add_pd(_mm256_mul_pd(ra, wza), _mm256_mul_pd(rb, wzb));
    _mm256_storeu_pd(s.vx + q, _mm256_sub_pd(_mm256_sub_pd(vxa, vxb),
                                             _mm256_sub_pd(_mm256_mul_pd(cy, nz), _mm256_mul_pd(cz, ny))));
    _mm256_storeu_pd(s.vy + q, _mm256_sub_pd(_mm256_sub_pd(vya, vyb),
                                             _mm256_sub_pd(_mm256_mul_pd(cz, nx), _mm256_mul_pd(cx, nz))));
    _mm256_storeu_pd(s.vz + q, _mm256_sub_pd(_mm256_sub_pd(vza, vzb),
                                             _mm256_sub_pd(_mm256_mul_pd(cx, ny), _mm256_mul_pd(cy, nx))));
    _mm256_storeu_pd(s.wrx + q, _mm256_sub_pd(wxa, wxb));
    _mm256_storeu_pd(s.wry + q, _mm256_sub_pd(wya, wyb));
    _mm256_storeu_pd(s.wrz + q, _mm256_sub_pd(wza, wzb));
    for (double* out : {s.fn, s.ftx, s.fty, s.ftz, s.mx, s.my, s.mz, s.kn}) _mm256_storeu_pd(out + q, zero);
  }
  alignas(32) double lanes[4];
  _mm256_store_pd(lanes, worst4);
  double worst = 0;
  for (double w : lanes) worst = std::max(worst, w);
  for (; q < q1; ++q) worst = std::max(worst, one_contact(in, s, q));
  return worst;
}
#endif

}  // namespace

PairGeometry pair_geometry_for(SimdLevel level) {
#if GRAINLAB_SIMD_DISPATCH
  if (level != SimdLevel::baseline) return geometry_avx2;
#endif
  (void)level;
  return geometry_scalar;
}

}  // namespace grainlab::detail
