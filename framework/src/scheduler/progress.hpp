#pragma once
// Progress of a long stage: a rewriting line with percent and ETA on a terminal, plain log
// lines (at most every 30 s) otherwise.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <string>

namespace grainlab::detail {

class Progress {
 public:
  Progress(std::string stage, bool quiet)
      : stage_(std::move(stage)), quiet_(quiet), tty_(isatty(STDERR_FILENO) != 0),
        t0_(clock::now()), last_(t0_) {}

  void update(double fraction, long long step) {
    if (quiet_) return;
    const auto now = clock::now();
    const double since = std::chrono::duration<double>(now - last_).count();
    if (since < (tty_ ? 0.5 : 30.0)) return;
    last_ = now;
    const double elapsed = std::chrono::duration<double>(now - t0_).count();
    char buf[200];
    if (fraction > 0 && fraction <= 1) {
      const double eta = elapsed * (1 - fraction) / fraction;
      std::snprintf(buf, sizeof buf, "[grainlab] %s: %5.1f %%  step %lld  elapsed %s  ETA %s",
                    stage_.c_str(), 100 * fraction, step, fmt(elapsed).c_str(), fmt(eta).c_str());
    } else {
      std::snprintf(buf, sizeof buf, "[grainlab] %s: step %lld  elapsed %s", stage_.c_str(),
                    step, fmt(elapsed).c_str());
    }
    std::fprintf(stderr, tty_ ? "\r%s\033[K" : "%s\n", buf);
    printed_ = true;
  }
  void finish(long long step) {
    if (quiet_) return;
    if (tty_ && printed_) std::fprintf(stderr, "\n");
    const double elapsed = std::chrono::duration<double>(clock::now() - t0_).count();
    std::fprintf(stderr, "[grainlab] %s: finished at step %lld in %s\n", stage_.c_str(), step,
                 fmt(elapsed).c_str());
  }

 private:
  using clock = std::chrono::steady_clock;
  static std::string fmt(double s) {
    char b[32];
    if (s < 60) std::snprintf(b, sizeof b, "%.0fs", s);
    else if (s < 3600) std::snprintf(b, sizeof b, "%dm%02ds", int(s) / 60, int(s) % 60);
    else std::snprintf(b, sizeof b, "%dh%02dm", int(s) / 3600, (int(s) % 3600) / 60);
    return b;
  }
  std::string stage_;
  bool quiet_, tty_;
  clock::time_point t0_, last_;
  bool printed_ = false;
};

}  // namespace grainlab::detail
