// The force pass's contact test (framework/src/engine/pair_detect.hpp) at every vector
// level against its definition: a candidate touches when (ex ex + ey ey) + ez ez <
// (r_i + r_j)^2, rounded in that order; the touching ones are listed in candidate order
// (their order is the contact set's, hence every particle's summation order) and a pair
// that no longer touches has its slot cleared, the others' slots untouched. The levels
// must agree exactly, window by window, tails of every width included.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "../../framework/src/engine/pair_detect.hpp"
#include "simd_levels.hpp"

namespace grainlab {
namespace {

struct Scene {
  std::vector<double> xr;  // x, y, z, r per particle
  std::vector<std::uint32_t> ci, cj, slot;
  void particle(double x, double y, double z, double r) { xr.insert(xr.end(), {x, y, z, r}); }
  void candidate(std::uint32_t i, std::uint32_t j, std::uint32_t s) {
    ci.push_back(i); cj.push_back(j); slot.push_back(s);
  }
};

bool touches(const Scene& s, std::size_t k) {
  const double* a = s.xr.data() + 4 * s.ci[k];
  const double* b = s.xr.data() + 4 * s.cj[k];
  const double ex = a[0] - b[0], ey = a[1] - b[1], ez = a[2] - b[2], sum = a[3] + b[3];
  return ex * ex + ey * ey + ez * ez < sum * sum;
}

struct Listed {
  std::vector<std::uint32_t> touching, slot;
  bool operator==(const Listed&) const = default;
};

Listed by_definition(const Scene& s, std::uint32_t k0, std::uint32_t k1) {
  Listed out{{}, s.slot};
  for (std::uint32_t k = k0; k < k1; ++k) {
    if (touches(s, k)) out.touching.push_back(k);
    else out.slot[k] = 0;
  }
  return out;
}

Listed detected(detail::DetectPairs f, const Scene& s, std::uint32_t k0, std::uint32_t k1) {
  Listed out{{}, s.slot};
  std::vector<std::uint32_t> T(s.ci.size() + 1, 0xdeadbeefu);  // one spare past the window
  const std::uint32_t m = f(k0, k1, s.xr.data(), s.ci.data(), s.cj.data(), out.slot.data(), T.data());
  EXPECT_EQ(T[k1], 0xdeadbeefu) << "wrote past the window";
  if (k0 > 0) EXPECT_EQ(T[k0 - 1], 0xdeadbeefu) << "wrote before the window";
  out.touching.assign(T.begin() + k0, T.begin() + k0 + m);
  return out;
}

std::vector<SimdLevel> levels() { return testing::supported_levels(); }

TEST(PairDetect, EveryLevelListsTheTouchingPairsAndClearsTheSeparated) {
  // 80 particles in a small box (about a fifth of the candidates touch), windows of every
  // length from 0 to 40 starting anywhere, half the slots set (contacts of the last step).
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> pos(-2e-3, 2e-3), rad(4e-4, 1.2e-3);
  std::uniform_int_distribution<std::uint32_t> who(0, 79), set(0, 1), place(1, 1000);
  Scene s;
  for (int p = 0; p < 80; ++p) s.particle(pos(rng), pos(rng), pos(rng), rad(rng));
  for (int k = 0; k < 400; ++k) s.candidate(who(rng), who(rng), set(rng) ? place(rng) : 0);
  std::size_t touching = 0, cleared = 0;
  for (std::uint32_t len = 0; len <= 40; ++len)
    for (std::uint32_t k0 : {0u, 1u, 3u, 57u, 359u}) {
      const std::uint32_t k1 = k0 + len;
      const Listed want = by_definition(s, k0, k1);
      touching += want.touching.size();
      for (std::uint32_t k = k0; k < k1; ++k) cleared += s.slot[k] != want.slot[k];
      for (SimdLevel level : levels())
        EXPECT_EQ(detected(detail::detect_pairs_for(level), s, k0, k1), want)
            << simd_name(level) << ", window [" << k0 << ", " << k1 << ")";
    }
  EXPECT_GT(touching, 500u);  // the windows did hold contacts
  EXPECT_GT(cleared, 500u);   // and separations
}

TEST(PairDetect, TheTestIsStrictAndRoundedAsDefined) {
  // Four candidates, one vector's worth, and a fifth for the scalar tail:
  //   0: distance exactly r_i + r_j = 2: not touching (strict)
  //   1: a hair closer: touching
  //   2: r_j = 2^-53 makes r_i + r_j round to 1, and the distance is 1: not touching
  //      (a test that added the radii in another way, or squared before adding, could
  //      tell the difference)
  //   3: a non-finite position: not touching, its slot cleared
  //   4: (the tail) the same as 1
  Scene s;
  s.particle(0, 0, 0, 1);
  s.particle(2, 0, 0, 1);
  s.particle(0, std::nextafter(2.0, 0.0), 0, 1);
  s.particle(0, 0, 1, std::ldexp(1.0, -53));
  s.particle(std::numeric_limits<double>::quiet_NaN(), 0, 0, 1);
  s.candidate(0, 1, 5);
  s.candidate(0, 2, 6);
  s.candidate(0, 3, 7);
  s.candidate(4, 0, 8);
  s.candidate(2, 0, 9);
  ASSERT_EQ(1.0 + std::ldexp(1.0, -53), 1.0);
  const Listed want{{1, 4}, {0, 6, 0, 0, 9}};
  ASSERT_EQ(by_definition(s, 0, 5), want);
  for (SimdLevel level : levels())
    EXPECT_EQ(detected(detail::detect_pairs_for(level), s, 0, 5), want) << simd_name(level);
}

TEST(PairDetect, TheSquaredDistanceIsSummedInTheDefinitionsOrder) {
  // Candidates on the boundary: (r_i + r_j)^2 lies between (ex ex + ey ey) + ez ez and
  // the same three squares summed in another order, so that exactly one of the two
  // orders calls the pair touching. Any other order in any lane changes the list.
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> comp(-1.0, 1.0);
  Scene s;
  s.particle(0, 0, 0, 0);  // particle 0: the origin, radius 0 (so r_i + r_j is exact)
  std::vector<std::uint32_t> want;
  while (s.ci.size() < 64) {
    const double ex = comp(rng), ey = comp(rng), ez = comp(rng);
    const double def = ex * ex + ey * ey + ez * ez;
    for (const double other : {ex * ex + ez * ez + ey * ey, ey * ey + ez * ez + ex * ex,
                               ex * ex + (ey * ey + ez * ez)}) {
      if (other == def) continue;
      // a sum of radii whose square lies in (lo, hi]: touching under the lower order only
      const double lo = std::min(def, other), hi = std::max(def, other);
      double r = std::sqrt(hi);
      for (int step = 0; step < 8 && !(r * r > lo && r * r <= hi); ++step)
        r = std::nextafter(r, r * r > hi ? 0.0 : 2.0);
      if (!(r * r > lo && r * r <= hi)) continue;
      const auto k = static_cast<std::uint32_t>(s.ci.size());
      s.particle(ex, ey, ez, r);
      s.candidate(static_cast<std::uint32_t>(s.xr.size() / 4 - 1), 0, 1);
      if (def < r * r) want.push_back(k);
      break;
    }
  }
  const auto k1 = static_cast<std::uint32_t>(s.ci.size());
  ASSERT_EQ(by_definition(s, 0, k1).touching, want);
  ASSERT_GT(want.size(), 10u);       // both verdicts occur
  ASSERT_LT(want.size(), k1 - 10u);
  for (SimdLevel level : levels())
    EXPECT_EQ(detected(detail::detect_pairs_for(level), s, 0, k1).touching, want) << simd_name(level);
}

}  // namespace
}  // namespace grainlab
