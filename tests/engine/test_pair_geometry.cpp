// The force pass's contact geometry (framework/src/engine/pair_geometry.hpp) at every
// vector level against its definition, bit for bit: each touching pair's particles and
// type, overlap, normal, effective radius and mass, relative velocity at the contact
// point, relative spin, zeroed outputs, its history's source and its new slot, and the
// largest overlap fraction. Windows of every length from 0 to 21 and starting anywhere,
// so every tail width of the four-wide loop is checked.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "../../framework/src/engine/pair_geometry.hpp"
#include "simd_levels.hpp"

namespace grainlab {
namespace {

struct Scene {
  std::vector<double> xr, pk;  // 4 and 8 doubles per particle
  std::vector<std::uint32_t> ci, cj, slot, touch;
  std::vector<std::uint16_t> type;
};

Scene random_scene(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> pos(-2e-3, 2e-3), rad(4e-4, 1.2e-3), vel(-0.1, 0.1),
      spin(-50, 50), mass(1e-6, 1e-5);
  std::uniform_int_distribution<std::uint32_t> who(0, 59), place(0, 3);
  Scene s;
  for (int p = 0; p < 60; ++p) {
    s.xr.insert(s.xr.end(), {pos(rng), pos(rng), pos(rng), rad(rng)});
    s.pk.insert(s.pk.end(), {vel(rng), vel(rng), vel(rng), mass(rng), spin(rng), spin(rng), spin(rng), 0});
  }
  for (std::uint32_t k = 0; k < 200; ++k) {
    std::uint32_t a = who(rng), b = who(rng);
    if (a == b) b = (a + 1) % 60;
    s.ci.push_back(a); s.cj.push_back(b);
    s.type.push_back(static_cast<std::uint16_t>(k % 5));
    s.slot.push_back(place(rng) ? k + 7 : 0);  // a carried contact, or a new one
    if (k % 3 != 1) s.touch.push_back(k);        // the touching ones, in candidate order
  }
  return s;
}

// What contact q must hold, written into `set` (the definition: force_pass.cpp's
// contact pass before it moved out)
double define(const Scene& in, std::vector<std::uint32_t>& slot, std::vector<std::uint32_t>& src,
              detail::ContactSet& s, std::uint32_t q) {
  const std::uint32_t k = in.touch[q], a = in.ci[k], b = in.cj[k];
  const double* XA = in.xr.data() + 4 * a;
  const double* XB = in.xr.data() + 4 * b;
  const double* A = in.pk.data() + 8 * a;
  const double* B = in.pk.data() + 8 * b;
  const double ex = XA[0] - XB[0], ey = XA[1] - XB[1], ez = XA[2] - XB[2];
  const double ra = XA[3], rb = XB[3], sum = ra + rb;
  const double r = std::sqrt(ex * ex + ey * ey + ez * ez), inv = 1.0 / r;
  const double nx = ex * inv, ny = ey * inv, nz = ez * inv;
  s.i[q] = a; s.j[q] = b; s.pair_type[q] = in.type[k];
  s.overlap[q] = sum - r;
  s.nx[q] = nx; s.ny[q] = ny; s.nz[q] = nz;
  s.reff[q] = ra * rb / sum;
  s.meff[q] = A[3] * B[3] / (A[3] + B[3]);
  const double cx = ra * A[4] + rb * B[4], cy = ra * A[5] + rb * B[5], cz = ra * A[6] + rb * B[6];
  s.vx[q] = A[0] - B[0] - (cy * nz - cz * ny);
  s.vy[q] = A[1] - B[1] - (cz * nx - cx * nz);
  s.vz[q] = A[2] - B[2] - (cx * ny - cy * nx);
  s.wrx[q] = A[4] - B[4]; s.wry[q] = A[5] - B[5]; s.wrz[q] = A[6] - B[6];
  s.fn[q] = s.ftx[q] = s.fty[q] = s.ftz[q] = s.mx[q] = s.my[q] = s.mz[q] = s.kn[q] = 0;
  src[q] = slot[k];
  slot[k] = q + 1;
  return (sum - r) / std::min(ra, rb);
}

std::vector<SimdLevel> levels() { return testing::supported_levels(); }

std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v); }

TEST(PairGeometry, EveryLevelWritesTheDefinitionsBits) {
  std::mt19937_64 rng(5);
  const Scene scene = random_scene(rng);
  const std::size_t n = scene.touch.size();
  std::size_t checked = 0;
  for (std::uint32_t len = 0; len <= 21; ++len)
    for (std::uint32_t q0 : {0u, 1u, 2u, 3u, 77u}) {
      const std::uint32_t q1 = q0 + len;
      ASSERT_LE(q1, n);
      detail::ContactSet want;
      want.reserve(n, 0);
      std::vector<std::uint32_t> want_slot = scene.slot, want_src(n, 0xdeadbeefu);
      double want_worst = 0;
      for (std::uint32_t q = q0; q < q1; ++q)
        want_worst = std::max(want_worst, define(scene, want_slot, want_src, want, q));
      for (SimdLevel level : levels()) {
        detail::ContactSet got;
        got.reserve(n, 0);
        std::vector<std::uint32_t> slot = scene.slot, src(n, 0xdeadbeefu);
        const detail::PairSources in{scene.xr.data(), scene.pk.data(), scene.ci.data(),
                                     scene.cj.data(), scene.type.data(), slot.data(),
                                     scene.touch.data(), src.data()};
        const double worst = detail::pair_geometry_for(level)(in, got, q0, q1);
        const char* name = simd_name(level);
        EXPECT_EQ(bits(worst), bits(want_worst)) << name << " [" << q0 << ", " << q1 << ")";
        EXPECT_EQ(slot, want_slot) << name;
        EXPECT_EQ(src, want_src) << name << ": and nothing outside the window";
        for (std::uint32_t q = q0; q < q1; ++q) {
          EXPECT_EQ(got.i[q], want.i[q]);
          EXPECT_EQ(got.j[q], want.j[q]);
          EXPECT_EQ(got.pair_type[q], want.pair_type[q]);
          for (double* detail::ContactSet::*col :
               {&detail::ContactSet::overlap, &detail::ContactSet::nx, &detail::ContactSet::ny,
                &detail::ContactSet::nz, &detail::ContactSet::reff, &detail::ContactSet::meff,
                &detail::ContactSet::vx, &detail::ContactSet::vy, &detail::ContactSet::vz,
                &detail::ContactSet::wrx, &detail::ContactSet::wry, &detail::ContactSet::wrz,
                &detail::ContactSet::fn, &detail::ContactSet::ftx, &detail::ContactSet::fty,
                &detail::ContactSet::ftz, &detail::ContactSet::mx, &detail::ContactSet::my,
                &detail::ContactSet::mz, &detail::ContactSet::kn})
            EXPECT_EQ(bits((got.*col)[q]), bits((want.*col)[q])) << name << ", contact " << q;
          ++checked;
        }
      }
    }
  EXPECT_GT(checked, 500u);
}

}  // namespace
}  // namespace grainlab
