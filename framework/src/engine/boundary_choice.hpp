#pragma once
// How the force pass's threads hand each other their boundary: through the shared record
// arrays, or through streamed views and mailboxes (thread_views.hpp). Both give the same
// bits. Which is faster depends on how far apart the two cores are, and a virtual
// machine may move its CPUs at any time: on the bench scene (docs/performance.md) the
// streamed views were 8 % faster with the CPUs far apart (about 200 ns a line) and 2.5 %
// slower with them near (about 65 ns), where the shared lines come from the other core's
// cache faster than the streamed ones from memory.
//
// So the pass measures, as FFTW plans: each way runs kTrial passes, and the one whose
// median pass time is shorter runs the next kRun passes; then both are tried again. The
// loser costs at most kTrial of every 2 kTrial + kRun passes. GRAINLAB_BOUNDARY=shared or
// streamed fixes the way (tests, measurements); auto (the default) measures.
#include <algorithm>
#include <array>
#include <cstdlib>
#include <string>
#include <vector>

#include "grainlab/errors.hpp"

namespace grainlab::detail {

class BoundaryChoice {
 public:
  enum class Way { shared = 0, streamed = 1 };
  static constexpr int kTrial = 24, kRun = 480;

  BoundaryChoice() {
    const char* e = std::getenv("GRAINLAB_BOUNDARY");
    const std::string v = e ? e : "auto";
    if (v == "shared") fixed_ = int(Way::shared);
    else if (v == "streamed") fixed_ = int(Way::streamed);
    else if (v != "auto")
      throw InputError("GRAINLAB_BOUNDARY=" + v + ": must be auto, shared or streamed");
  }

  // the way for the next pass
  Way way() const {
    if (fixed_ >= 0) return Way(fixed_);
    if (phase_ < 2) return Way(phase_ ^ first_);  // the trials, alternating which goes first
    return best_;
  }

  // the pass just done (by way()) took `seconds`
  void record(double seconds) {
    if (fixed_ >= 0) return;
    ++count_;
    if (phase_ < 2) {
      times_[int(way())].push_back(seconds);
      if (count_ < kTrial) return;
      count_ = 0;
      if (++phase_ < 2) return;
      best_ = median(times_[1]) < median(times_[0]) ? Way::streamed : Way::shared;
      ++decisions_;
      return;
    }
    if (count_ < kRun) return;
    count_ = 0;  // try both again
    phase_ = 0;
    first_ ^= 1;
    times_[0].clear();
    times_[1].clear();
  }

  int decisions() const { return decisions_; }

 private:
  int fixed_ = -1;  // a Way, or -1: measure
  int phase_ = 0;   // 0, 1: trials; 2: running the best
  int first_ = 1;   // which way the next trials begin with
  int count_ = 0;   // passes in this phase
  int decisions_ = 0;
  Way best_ = Way::streamed;
  std::array<std::vector<double>, 2> times_;

  static double median(std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(v.size() / 2), v.end());
    return v[v.size() / 2];
  }
};

}  // namespace grainlab::detail
