// The per-particle loops of a step (framework/src/engine/particle_steps.hpp) at every
// vector level against their definitions, bit for bit: the half kick, the kick with the
// drift and its largest squared displacement, the finiteness test. Ranges of every length
// from 0 to 13 starting anywhere (every tail of a four- or eight-wide loop).
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "../../framework/src/engine/particle_steps.hpp"
#include "simd_levels.hpp"

namespace grainlab {
namespace {

std::vector<SimdLevel> levels() { return testing::supported_levels(); }

Particles random_particles(std::size_t n, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1, 1), pos(0.5, 1.5);
  Particles P;
  for (auto* c : {&P.x, &P.y, &P.z, &P.vx, &P.vy, &P.vz, &P.wx, &P.wy, &P.wz, &P.fx, &P.fy, &P.fz,
                  &P.tx, &P.ty, &P.tz, &P.inv_mass, &P.inv_inertia}) {
    c->resize(n);
    for (double& v : *c) v = u(rng);
  }
  for (double& v : P.inv_mass) v = pos(rng) * 1e3;
  for (double& v : P.inv_inertia) v = pos(rng) * 1e8;
  return P;
}

// the definitions, one particle at a time
void kick_one(Particles& P, std::size_t a, double h) {
  const double im = h * P.inv_mass[a], ii = h * P.inv_inertia[a];
  P.vx[a] += im * P.fx[a]; P.vy[a] += im * P.fy[a]; P.vz[a] += im * P.fz[a];
  P.wx[a] += ii * P.tx[a]; P.wy[a] += ii * P.ty[a]; P.wz[a] += ii * P.tz[a];
}

bool same_bits(const Particles& A, const Particles& B) {
  for (auto c : {&Particles::x, &Particles::y, &Particles::z, &Particles::vx, &Particles::vy,
                 &Particles::vz, &Particles::wx, &Particles::wy, &Particles::wz})
    for (std::size_t a = 0; a < (A.*c).size(); ++a)
      if (std::bit_cast<std::uint64_t>((A.*c)[a]) != std::bit_cast<std::uint64_t>((B.*c)[a])) return false;
  return true;
}

TEST(ParticleSteps, EveryLevelKicksAndDriftsAsDefined) {
  std::mt19937_64 rng(4);
  const std::size_t n = 24;
  const Particles start = random_particles(n, rng);
  std::vector<double> x0(start.x), y0(start.y), z0(start.z);
  for (double& v : x0) v += 1e-3;
  y0[5] = std::numeric_limits<double>::quiet_NaN();  // a NaN displacement: ignored
  const double dt = 2e-6, h = 1e-6;
  for (std::size_t len = 0; len <= 13; ++len)
    for (std::size_t a0 : {0u, 1u, 3u, 10u}) {
      const std::size_t a1 = a0 + len;
      Particles kicked = start, drifted = start;
      double worst = 0;
      for (std::size_t a = a0; a < a1; ++a) {
        kick_one(kicked, a, h);
        kick_one(drifted, a, h);
        drifted.x[a] += dt * drifted.vx[a]; drifted.y[a] += dt * drifted.vy[a]; drifted.z[a] += dt * drifted.vz[a];
        const double ex = drifted.x[a] - x0[a], ey = drifted.y[a] - y0[a], ez = drifted.z[a] - z0[a];
        worst = std::max(worst, ex * ex + ey * ey + ez * ez);
      }
      for (SimdLevel level : levels()) {
        const auto steps = detail::particle_steps_for(level);
        Particles P = start;
        steps.half_kick(P, a0, a1, h);
        EXPECT_TRUE(same_bits(P, kicked)) << simd_name(level) << " kick [" << a0 << ", " << a1 << ")";
        Particles Q = start;
        const double w = steps.kick_drift(Q, x0.data(), y0.data(), z0.data(), a0, a1, dt, h);
        EXPECT_TRUE(same_bits(Q, drifted)) << simd_name(level) << " drift [" << a0 << ", " << a1 << ")";
        EXPECT_EQ(std::bit_cast<std::uint64_t>(w), std::bit_cast<std::uint64_t>(worst)) << simd_name(level);
      }
    }
}

TEST(ParticleSteps, EveryLevelFindsANonFiniteState) {
  std::mt19937_64 rng(6);
  const std::size_t n = 24;
  const double bad_values[] = {std::numeric_limits<double>::quiet_NaN(),
                               std::numeric_limits<double>::infinity(),
                               -std::numeric_limits<double>::infinity(),
                               std::numeric_limits<double>::max()};  // finite, but the sum overflows
  for (SimdLevel level : levels()) {
    const auto steps = detail::particle_steps_for(level);
    Particles P = random_particles(n, rng);
    EXPECT_EQ(steps.non_finite(P, 0, n), 0) << simd_name(level);
    for (std::size_t where : {std::size_t(0), std::size_t(5), std::size_t(22), std::size_t(23)})
      for (double bad : bad_values) {
        Particles Q = P;
        Q.fy[where] = bad;
        Q.fz[where] = bad;  // twice: max + max overflows
        for (std::size_t a0 : {std::size_t(0), where}) {
          EXPECT_EQ(steps.non_finite(Q, a0, n), 1) << simd_name(level) << " at " << where;
          EXPECT_EQ(steps.non_finite(Q, a0, where), 0) << simd_name(level) << ": outside the range";
        }
      }
  }
}

}  // namespace
}  // namespace grainlab
