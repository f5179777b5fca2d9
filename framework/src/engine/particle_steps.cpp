// The per-particle loops of a step at each vector level (particle_steps.hpp). The bodies
// are written once, on __restrict columns (through the Particles' vectors the compiler
// must assume a store may move them, and keeps the loops scalar), and inlined into one
// entry point per level.
#include "particle_steps.hpp"

#include <algorithm>
#include <cfloat>
#include <cmath>

#if GRAINLAB_SIMD_DISPATCH
#include <immintrin.h>
#endif

namespace grainlab::detail {

namespace {

// v += h a, w += h alpha: the half kick's one expression
[[gnu::always_inline]] inline void kick_columns(
    double* __restrict vx, double* __restrict vy, double* __restrict vz, double* __restrict wx,
    double* __restrict wy, double* __restrict wz, const double* __restrict fx,
    const double* __restrict fy, const double* __restrict fz, const double* __restrict tx,
    const double* __restrict ty, const double* __restrict tz, const double* __restrict inv_m,
    const double* __restrict inv_i, std::size_t a0, std::size_t a1, double h) {
  for (std::size_t a = a0; a < a1; ++a) {
    const double im = h * inv_m[a], ii = h * inv_i[a];
    vx[a] += im * fx[a]; vy[a] += im * fy[a]; vz[a] += im * fz[a];
    wx[a] += ii * tx[a]; wy[a] += ii * ty[a]; wz[a] += ii * tz[a];
  }
}

// the largest |v + h a|^2 of [a0, a1), each component rounded as kick_columns rounds it
// (the bound DemEngine::Impl::drift_bound is built on)
[[gnu::always_inline]] inline double next_speed_columns(
    const double* __restrict vx, const double* __restrict vy, const double* __restrict vz,
    const double* __restrict fx, const double* __restrict fy, const double* __restrict fz,
    const double* __restrict inv_m, std::size_t a0, std::size_t a1, double h) {
  double worst = 0;
  for (std::size_t a = a0; a < a1; ++a) {
    const double im = h * inv_m[a];
    const double ux = vx[a] + im * fx[a], uy = vy[a] + im * fy[a], uz = vz[a] + im * fz[a];
    worst = std::max(worst, ux * ux + uy * uy + uz * uz);
  }
  return worst;
}

[[gnu::always_inline]] inline void kick_body(Particles& P, std::size_t a0, std::size_t a1, double h) {
  kick_columns(P.vx.data(), P.vy.data(), P.vz.data(), P.wx.data(), P.wy.data(), P.wz.data(),
               P.fx.data(), P.fy.data(), P.fz.data(), P.tx.data(), P.ty.data(), P.tz.data(),
               P.inv_mass.data(), P.inv_inertia.data(), a0, a1, h);
}

[[gnu::always_inline]] inline void drift_body(double* __restrict x, double* __restrict y,
                                              double* __restrict z, const double* __restrict vx,
                                              const double* __restrict vy, const double* __restrict vz,
                                              std::size_t a0, std::size_t a1, double dt) {
  for (std::size_t a = a0; a < a1; ++a) { x[a] += dt * vx[a]; y[a] += dt * vy[a]; z[a] += dt * vz[a]; }
}

[[gnu::always_inline]] inline int non_finite_body(const Particles& P, std::size_t a0, std::size_t a1) {
  const double *__restrict x = P.x.data(), *__restrict y = P.y.data(), *__restrict z = P.z.data();
  const double *__restrict vx = P.vx.data(), *__restrict vy = P.vy.data(), *__restrict vz = P.vz.data();
  const double *__restrict fx = P.fx.data(), *__restrict fy = P.fy.data(), *__restrict fz = P.fz.data();
  const double *__restrict wx = P.wx.data(), *__restrict wy = P.wy.data(), *__restrict wz = P.wz.data();
  int bad = 0;
  for (std::size_t a = a0; a < a1; ++a) {
    const double s = x[a] + y[a] + z[a] + vx[a] + vy[a] + vz[a] + fx[a] + fy[a] + fz[a] + wx[a] +
                     wy[a] + wz[a];
    bad |= int(!(std::fabs(s) <= DBL_MAX));  // not finite: NaN or an infinity
  }
  return bad;
}

[[gnu::always_inline]] inline double displacement_body(const Particles& P, const double* __restrict x0,
                                                       const double* __restrict y0,
                                                       const double* __restrict z0, std::size_t a0,
                                                       std::size_t a1) {
  const double *__restrict x = P.x.data(), *__restrict y = P.y.data(), *__restrict z = P.z.data();
  double worst = 0;
  for (std::size_t a = a0; a < a1; ++a) {
    const double ex = x[a] - x0[a], ey = y[a] - y0[a], ez = z[a] - z0[a];
    worst = std::max(worst, ex * ex + ey * ey + ez * ez);
  }
  return worst;
}

void kick_scalar(Particles& P, std::size_t a0, std::size_t a1, double h) { kick_body(P, a0, a1, h); }

double kick_next_speed_scalar(Particles& P, std::size_t a0, std::size_t a1, double h) {
  kick_body(P, a0, a1, h);
  return next_speed_columns(P.vx.data(), P.vy.data(), P.vz.data(), P.fx.data(), P.fy.data(),
                            P.fz.data(), P.inv_mass.data(), a0, a1, h);
}

double kick_drift_scalar(Particles& P, const double* x0, const double* y0, const double* z0,
                         std::size_t a0, std::size_t a1, double dt, double h) {
  kick_body(P, a0, a1, h);
  drift_body(P.x.data(), P.y.data(), P.z.data(), P.vx.data(), P.vy.data(), P.vz.data(), a0, a1, dt);
  return displacement_body(P, x0, y0, z0, a0, a1);
}

int non_finite_scalar(const Particles& P, std::size_t a0, std::size_t a1) {
  return non_finite_body(P, a0, a1);
}

#if GRAINLAB_SIMD_DISPATCH
GRAINLAB_TARGET_AVX2 void kick_avx2(Particles& P, std::size_t a0, std::size_t a1, double h) {
  kick_body(P, a0, a1, h);
}

// The largest of four lanes (their order does not matter to a maximum).
GRAINLAB_TARGET_AVX2 inline double largest_lane(__m256d v) {
  alignas(32) double lanes[4];
  _mm256_store_pd(lanes, v);
  double worst = 0;
  for (double w : lanes) worst = std::max(worst, w);
  return worst;
}

// The largest squared displacement four lanes at a time: max_pd(d, worst) keeps worst
// when d is NaN, as std::max(worst, d) does, and the maximum does not depend on the order.
GRAINLAB_TARGET_AVX2 double displacement_avx2(const Particles& P, const double* x0, const double* y0,
                                              const double* z0, std::size_t a0, std::size_t a1) {
  const double *__restrict x = P.x.data(), *__restrict y = P.y.data(), *__restrict z = P.z.data();
  __m256d worst4 = _mm256_setzero_pd();
  std::size_t a = a0;
  for (; a + 4 <= a1; a += 4) {
    const __m256d ex = _mm256_sub_pd(_mm256_loadu_pd(x + a), _mm256_loadu_pd(x0 + a));
    const __m256d ey = _mm256_sub_pd(_mm256_loadu_pd(y + a), _mm256_loadu_pd(y0 + a));
    const __m256d ez = _mm256_sub_pd(_mm256_loadu_pd(z + a), _mm256_loadu_pd(z0 + a));
    const __m256d d = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(ex, ex), _mm256_mul_pd(ey, ey)),
                                    _mm256_mul_pd(ez, ez));
    worst4 = _mm256_max_pd(d, worst4);
  }
  return std::max(largest_lane(worst4), displacement_body(P, x0, y0, z0, a, a1));
}

// The kick and the next kick's speed in one loop, four lanes at a time: v + h a rounded
// as kick_columns rounds it (a product, then a sum), the next speed from the same
// products (max_pd keeps worst for a NaN, as std::max does).
GRAINLAB_TARGET_AVX2 double kick_next_speed_avx2(Particles& P, std::size_t a0, std::size_t a1,
                                                 double h) {
  double *__restrict vx = P.vx.data(), *__restrict vy = P.vy.data(), *__restrict vz = P.vz.data();
  double *__restrict wx = P.wx.data(), *__restrict wy = P.wy.data(), *__restrict wz = P.wz.data();
  const double *__restrict fx = P.fx.data(), *__restrict fy = P.fy.data(), *__restrict fz = P.fz.data();
  const double *__restrict tx = P.tx.data(), *__restrict ty = P.ty.data(), *__restrict tz = P.tz.data();
  const double *__restrict inv_m = P.inv_mass.data(), *__restrict inv_i = P.inv_inertia.data();
  const __m256d h4 = _mm256_set1_pd(h);
  __m256d worst4 = _mm256_setzero_pd();
  std::size_t a = a0;
  for (; a + 4 <= a1; a += 4) {
    const __m256d im = _mm256_mul_pd(h4, _mm256_loadu_pd(inv_m + a));
    const __m256d ii = _mm256_mul_pd(h4, _mm256_loadu_pd(inv_i + a));
    const __m256d kx = _mm256_mul_pd(im, _mm256_loadu_pd(fx + a));
    const __m256d ky = _mm256_mul_pd(im, _mm256_loadu_pd(fy + a));
    const __m256d kz = _mm256_mul_pd(im, _mm256_loadu_pd(fz + a));
    const __m256d ux = _mm256_add_pd(_mm256_loadu_pd(vx + a), kx);
    const __m256d uy = _mm256_add_pd(_mm256_loadu_pd(vy + a), ky);
    const __m256d uz = _mm256_add_pd(_mm256_loadu_pd(vz + a), kz);
    _mm256_storeu_pd(vx + a, ux);
    _mm256_storeu_pd(vy + a, uy);
    _mm256_storeu_pd(vz + a, uz);
    _mm256_storeu_pd(wx + a, _mm256_add_pd(_mm256_loadu_pd(wx + a), _mm256_mul_pd(ii, _mm256_loadu_pd(tx + a))));
    _mm256_storeu_pd(wy + a, _mm256_add_pd(_mm256_loadu_pd(wy + a), _mm256_mul_pd(ii, _mm256_loadu_pd(ty + a))));
    _mm256_storeu_pd(wz + a, _mm256_add_pd(_mm256_loadu_pd(wz + a), _mm256_mul_pd(ii, _mm256_loadu_pd(tz + a))));
    const __m256d nx = _mm256_add_pd(ux, kx), ny = _mm256_add_pd(uy, ky), nz = _mm256_add_pd(uz, kz);
    const __m256d d = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(nx, nx), _mm256_mul_pd(ny, ny)),
                                    _mm256_mul_pd(nz, nz));
    worst4 = _mm256_max_pd(d, worst4);
  }
  kick_columns(vx, vy, vz, wx, wy, wz, fx, fy, fz, tx, ty, tz, inv_m, inv_i, a, a1, h);
  return std::max(largest_lane(worst4), next_speed_columns(vx, vy, vz, fx, fy, fz, inv_m, a, a1, h));
}

GRAINLAB_TARGET_AVX2 double kick_drift_avx2(Particles& P, const double* x0, const double* y0,
                                            const double* z0, std::size_t a0, std::size_t a1,
                                            double dt, double h) {
  kick_body(P, a0, a1, h);
  drift_body(P.x.data(), P.y.data(), P.z.data(), P.vx.data(), P.vy.data(), P.vz.data(), a0, a1, dt);
  return displacement_avx2(P, x0, y0, z0, a0, a1);
}

GRAINLAB_TARGET_AVX2 int non_finite_avx2(const Particles& P, std::size_t a0, std::size_t a1) {
  return non_finite_body(P, a0, a1);
}
#endif

}  // namespace

ParticleSteps particle_steps_for(SimdLevel level) {
#if GRAINLAB_SIMD_DISPATCH
  if (level != SimdLevel::baseline)
    return {kick_avx2, kick_drift_avx2, kick_next_speed_avx2, non_finite_avx2};
#endif
  (void)level;
  return {kick_scalar, kick_drift_scalar, kick_next_speed_scalar, non_finite_scalar};
}

}  // namespace grainlab::detail
