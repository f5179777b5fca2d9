// The force pass's particle records (framework/src/engine/particle_records.hpp) at every
// vector level: xr holds x, y, z, r and pk vx, vy, vz, m, wx, wy, wz, 0 of each particle
// of the range, and nothing outside the range is written. Ranges of every length from 0
// to 13 starting anywhere, so every tail width of the four-wide loop is checked.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <vector>

#include "../../framework/src/engine/particle_records.hpp"
#include "simd_levels.hpp"

namespace grainlab {
namespace {

std::vector<SimdLevel> levels() { return testing::supported_levels(); }

TEST(ParticleRecords, EveryLevelPacksTheColumnsOfTheRange) {
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(-1, 1);
  Particles P;
  const std::size_t n = 24;
  for (auto* c : {&P.x, &P.y, &P.z, &P.radius, &P.vx, &P.vy, &P.vz, &P.mass, &P.wx, &P.wy, &P.wz}) {
    c->resize(n);
    for (double& v : *c) v = u(rng);
  }
  constexpr double kUnwritten = -12345.0;
  for (std::size_t len = 0; len <= 13; ++len)
    for (std::size_t a0 : {0u, 1u, 3u, 10u}) {
      const std::size_t a1 = a0 + len;
      for (SimdLevel level : levels()) {
        std::vector<double> xr(4 * n, kUnwritten), pk(8 * n, kUnwritten);
        detail::pack_particles_for(level)(P, xr.data(), pk.data(), a0, a1);
        for (std::size_t a = 0; a < n; ++a) {
          const bool in = a >= a0 && a < a1;
          const double want_xr[4] = {P.x[a], P.y[a], P.z[a], P.radius[a]};
          const double want_pk[8] = {P.vx[a], P.vy[a], P.vz[a], P.mass[a], P.wx[a], P.wy[a], P.wz[a], 0};
          for (int k = 0; k < 4; ++k)
            EXPECT_EQ(xr[4 * a + k], in ? want_xr[k] : kUnwritten) << simd_name(level) << " particle " << a;
          for (int k = 0; k < 8; ++k)
            EXPECT_EQ(pk[8 * a + k], in ? want_pk[k] : kUnwritten) << simd_name(level) << " particle " << a;
        }
      }
    }
}

}  // namespace
}  // namespace grainlab
