// The choice between the shared arrays and the streamed views at the threads' boundary
// (framework/src/engine/boundary_choice.hpp): by the median pass time of each way's
// trials, tried again after every run, and fixed by GRAINLAB_BOUNDARY.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "../../framework/src/engine/boundary_choice.hpp"
#include "grainlab/errors.hpp"

using grainlab::detail::BoundaryChoice;
using Way = BoundaryChoice::Way;

namespace {

// One pass by c's way, timed as `cost` says for that way.
template <class Cost>
void pass(BoundaryChoice& c, Cost cost) {
  c.record(cost(c.way()));
}

struct EnvBoundary {  // sets GRAINLAB_BOUNDARY for one scope
  explicit EnvBoundary(const char* v) { setenv("GRAINLAB_BOUNDARY", v, 1); }
  ~EnvBoundary() { unsetenv("GRAINLAB_BOUNDARY"); }
};

}  // namespace

TEST(BoundaryChoice, RunsTheFasterWayAndTriesBothAgain) {
  unsetenv("GRAINLAB_BOUNDARY");
  BoundaryChoice c;
  auto streamed_faster = [](Way w) { return w == Way::streamed ? 1.00 : 1.08; };
  auto shared_faster = [](Way w) { return w == Way::streamed ? 1.025 : 1.00; };
  int trial_passes[2] = {0, 0};
  for (int k = 0; k < 2 * BoundaryChoice::kTrial; ++k) {
    ++trial_passes[int(c.way())];
    pass(c, streamed_faster);
  }
  EXPECT_EQ(trial_passes[0], BoundaryChoice::kTrial);  // each way had its trial
  EXPECT_EQ(trial_passes[1], BoundaryChoice::kTrial);
  EXPECT_EQ(c.decisions(), 1);
  for (int k = 0; k < BoundaryChoice::kRun; ++k) {
    ASSERT_EQ(c.way(), Way::streamed) << "pass " << k << " of the run";
    pass(c, streamed_faster);
  }
  // the cores moved: the shared arrays are faster now, and the next trials find it
  for (int k = 0; k < 2 * BoundaryChoice::kTrial; ++k) pass(c, shared_faster);
  EXPECT_EQ(c.decisions(), 2);
  for (int k = 0; k < BoundaryChoice::kRun; ++k) {
    ASSERT_EQ(c.way(), Way::shared) << "pass " << k << " of the second run";
    pass(c, shared_faster);
  }
}

TEST(BoundaryChoice, ASlowPassInATrialDoesNotDecide) {
  // the median: one pass that lost its core for a while (100 x) does not count
  unsetenv("GRAINLAB_BOUNDARY");
  BoundaryChoice c;
  int k = 0;
  for (; c.decisions() == 0; ++k) {
    const Way w = c.way();
    const double t = (w == Way::streamed ? 1.0 : 1.1) * (w == Way::streamed && k % 24 == 3 ? 100 : 1);
    c.record(t);
  }
  EXPECT_EQ(c.way(), Way::streamed);
}

TEST(BoundaryChoice, TheEnvironmentFixesTheWay) {
  for (const char* v : {"shared", "streamed"}) {
    EnvBoundary env(v);
    BoundaryChoice c;
    const Way want = std::string(v) == "shared" ? Way::shared : Way::streamed;
    for (int k = 0; k < 3 * BoundaryChoice::kRun; ++k) {
      ASSERT_EQ(c.way(), want) << v << ", pass " << k;
      c.record(c.way() == want ? 10.0 : 1.0);  // slower, but fixed
    }
    EXPECT_EQ(c.decisions(), 0);
  }
  EnvBoundary env("fast");
  try {
    BoundaryChoice c;
    ADD_FAILURE() << "no error for GRAINLAB_BOUNDARY=fast";
  } catch (const grainlab::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("GRAINLAB_BOUNDARY=fast: must be auto, shared or streamed"),
              std::string::npos)
        << e.what();
  }
}
