// The neighbour search's inner loop (framework/src/engine/cell_search.hpp) at every
// vector level against the list's definition: b > self with |x_a - x_b| < (r_a + r_b) +
// skin, added in that order. The order matters at the last bit: with r_a = 1e-16, r_b = 1
// and skin = 1e-16, (r_a + r_b) + skin is 1 but (r_a + skin) + r_b is 1 + 2^-52, so a pair
// at distance 1 is a candidate under the second order only. The levels must agree element
// for element and in order, since the candidates' order is the contacts' summation order.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "../../framework/src/engine/cell_search.hpp"
#include "simd_levels.hpp"

namespace grainlab {
namespace {

struct CellRun {
  std::vector<double> x, y, z, r;
  std::vector<std::uint32_t> id;
  detail::CellColumns columns() const { return {x.data(), y.data(), z.data(), r.data(), id.data()}; }
};

std::vector<std::uint32_t> by_definition(const CellRun& run, double xa, double ya, double za, double ra,
                                         double skin, std::uint32_t self) {
  std::vector<std::uint32_t> out;
  for (std::size_t q = 0; q < run.id.size(); ++q) {
    const double ex = xa - run.x[q], ey = ya - run.y[q], ez = za - run.z[q];
    const double cut = ra + run.r[q] + skin;
    if (ex * ex + ey * ey + ez * ez < cut * cut && run.id[q] > self) out.push_back(run.id[q]);
  }
  return out;
}

std::vector<std::uint32_t> searched(detail::RunSearch f, const CellRun& run, double xa, double ya, double za,
                                    double ra, double skin, std::uint32_t self) {
  std::vector<std::uint32_t> out(run.id.size() + 1, 0xdeadbeefu);  // room for the run, one spare
  const std::size_t w = f(run.columns(), 0, static_cast<std::uint32_t>(run.id.size()), xa, ya, za, ra, skin,
                          self, out.data(), 0);
  EXPECT_EQ(out[run.id.size()], 0xdeadbeefu) << "wrote past the run's room";
  out.resize(w);
  return out;
}

std::vector<SimdLevel> levels() { return testing::supported_levels(); }

TEST(CellSearch, EveryLevelListsTheDefinitionsPartnersInOrder) {
  // Random runs of every length from 0 to 40 (tails of every width), indices in random
  // order, about a third of the run within reach, the particle's own index among them.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> pos(-3e-3, 3e-3), rad(3e-4, 1.2e-3);
  std::uniform_int_distribution<std::uint32_t> idx(0, 200);
  std::size_t listed = 0;
  for (int trial = 0; trial < 400; ++trial) {
    CellRun run;
    const std::size_t len = std::size_t(trial) % 41;
    for (std::size_t q = 0; q < len; ++q) {
      run.x.push_back(pos(rng)); run.y.push_back(pos(rng)); run.z.push_back(pos(rng));
      run.r.push_back(rad(rng)); run.id.push_back(idx(rng));
    }
    const std::uint32_t self = idx(rng);
    if (len > 0) run.id[len / 2] = self;  // the particle itself: never its own partner
    const double ra = rad(rng), skin = 3e-4;
    const auto want = by_definition(run, 0, 0, 0, ra, skin, self);
    listed += want.size();
    for (SimdLevel level : levels())
      EXPECT_EQ(searched(detail::run_search_for(level), run, 0, 0, 0, ra, skin, self), want)
          << simd_name(level) << ", run of " << len;
  }
  EXPECT_GT(listed, 500u);  // the runs did hold partners
}

TEST(CellSearch, TheCutOffIsRoundedAsTheListDefinesIt) {
  // (r_a + r_b) + skin = 1 exactly; (r_a + skin) + r_b would be 1 + 2^-52. The first
  // particle sits at distance 1: not a candidate (the test is strict), but one under the
  // other order. The second, 2^-52 further, is neither; the third is well within reach.
  const double ra = 1e-16, skin = 1e-16;
  ASSERT_EQ(ra + 1.0 + skin, 1.0);
  ASSERT_GT(ra + skin + 1.0, 1.0);
  CellRun run;
  for (double d : {1.0, std::nextafter(1.0, 2.0), 0.5}) {
    run.x.push_back(d); run.y.push_back(0); run.z.push_back(0);
    run.r.push_back(1.0); run.id.push_back(static_cast<std::uint32_t>(run.id.size() + 10));
  }
  for (SimdLevel level : levels())
    EXPECT_EQ(searched(detail::run_search_for(level), run, 0, 0, 0, ra, skin, 0),
              (std::vector<std::uint32_t>{12}))
        << simd_name(level);
}

}  // namespace
}  // namespace grainlab
