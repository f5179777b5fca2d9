// The force pass's particle records at each vector level (particle_records.hpp).
#include "particle_records.hpp"

#include "transpose4.hpp"

#if GRAINLAB_SIMD_DISPATCH
#include <immintrin.h>
#endif

namespace grainlab::detail {

namespace {

inline void pack_one(const Particles& P, double* __restrict xr, double* __restrict pk, std::size_t a) {
  double* r = xr + 4 * a;
  r[0] = P.x[a]; r[1] = P.y[a]; r[2] = P.z[a]; r[3] = P.radius[a];
  double* q = pk + 8 * a;
  q[0] = P.vx[a]; q[1] = P.vy[a]; q[2] = P.vz[a]; q[3] = P.mass[a];
  q[4] = P.wx[a]; q[5] = P.wy[a]; q[6] = P.wz[a]; q[7] = 0;
}

void pack_scalar(const Particles& P, double* xr, double* pk, std::size_t a0, std::size_t a1) {
  for (std::size_t a = a0; a < a1; ++a) pack_one(P, xr, pk, a);
}

#if GRAINLAB_SIMD_DISPATCH
// four columns' values for four particles (r0..r3, one column each) as four rows,
// stored at out + stride * l
GRAINLAB_TARGET_AVX2 inline void rows(__m256d r0, __m256d r1, __m256d r2, __m256d r3, double* out,
                                      std::size_t stride) {
  transpose4(r0, r1, r2, r3);
  _mm256_storeu_pd(out, r0);
  _mm256_storeu_pd(out + stride, r1);
  _mm256_storeu_pd(out + 2 * stride, r2);
  _mm256_storeu_pd(out + 3 * stride, r3);
}

GRAINLAB_TARGET_AVX2 inline __m256d at(const std::vector<double>& column, std::size_t a) {
  return _mm256_loadu_pd(column.data() + a);
}

GRAINLAB_TARGET_AVX2 void pack_avx2(const Particles& P, double* xr, double* pk, std::size_t a0,
                                    std::size_t a1) {
  std::size_t a = a0;
  for (; a + 4 <= a1; a += 4) {
    rows(at(P.x, a), at(P.y, a), at(P.z, a), at(P.radius, a), xr + 4 * a, 4);
    rows(at(P.vx, a), at(P.vy, a), at(P.vz, a), at(P.mass, a), pk + 8 * a, 8);
    rows(at(P.wx, a), at(P.wy, a), at(P.wz, a), _mm256_setzero_pd(), pk + 8 * a + 4, 8);
  }
  for (; a < a1; ++a) pack_one(P, xr, pk, a);
}
#endif

}  // namespace

PackParticles pack_particles_for(SimdLevel level) {
#if GRAINLAB_SIMD_DISPATCH
  if (level != SimdLevel::baseline) return pack_avx2;
#endif
  (void)level;
  return pack_scalar;
}

}  // namespace grainlab::detail
