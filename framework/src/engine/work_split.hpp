#pragma once
// How the force pass divides its chunks among the threads: one contiguous range each,
// moved pass by pass towards equal busy times. The work per chunk follows the contacts
// there, and the last thread's first chunks gather after the others' hand-over, so equal
// ranges left one thread idle for 5-10 % of the pass (measured on the bench scene).
// Which thread does a chunk changes no result: every particle's sum has a fixed order.
#include <algorithm>
#include <cstddef>
#include <vector>

namespace grainlab::detail {

class WorkSplit {
 public:
  // Ranges for `chunks` chunks over `nt` threads; equal ranges again when either changes.
  void prepare(std::size_t chunks, std::size_t nt) {
    if (chunks == chunks_ && nt == share_.size()) return;
    chunks_ = chunks;
    share_.assign(nt, 1.0 / double(nt));
    busy_.assign(nt, 0.0);
    place_edges();
  }
  std::size_t start(std::size_t t) const { return edge_[t]; }  // t = nt: the end
  std::size_t threads() const { return share_.size(); }
  std::size_t chunks() const { return chunks_; }

  void record(std::size_t t, double seconds) { busy_[t] = seconds; }

  // After a pass: each thread's share moves a fifth of the way towards what its speed in
  // this pass (chunks per second) would give it. A fifth: one pass's times are noisy.
  void adapt() {
    const std::size_t nt = share_.size();
    if (nt < 2 || chunks_ < 2 * nt) return;
    std::vector<double> rate(nt);
    double sum = 0;
    for (std::size_t t = 0; t < nt; ++t) {
      const double n = double(edge_[t + 1] - edge_[t]);
      if (!(busy_[t] > 0)) return;  // a thread not timed: keep the split
      rate[t] = n / busy_[t];
      sum += rate[t];
    }
    for (std::size_t t = 0; t < nt; ++t) {
      share_[t] += 0.2 * (rate[t] / sum - share_[t]);
      share_[t] = std::max(share_[t], 0.1 / double(nt));  // never starve a thread
    }
    double total = 0;
    for (double x : share_) total += x;
    for (double& x : share_) x /= total;
    place_edges();
  }

 private:
  std::size_t chunks_ = ~std::size_t(0);
  std::vector<double> share_, busy_;
  std::vector<std::size_t> edge_{0};

  // Cumulative shares rounded to chunks; at least one chunk a thread when there are enough.
  void place_edges() {
    const std::size_t nt = share_.size();
    edge_.assign(nt + 1, 0);
    double cum = 0;
    for (std::size_t t = 1; t < nt; ++t) {
      cum += share_[t - 1];
      std::size_t e = static_cast<std::size_t>(cum * double(chunks_) + 0.5);
      if (chunks_ >= nt) e = std::clamp(e, edge_[t - 1] + 1, chunks_ - (nt - t));
      edge_[t] = std::min(std::max(e, edge_[t - 1]), chunks_);
    }
    edge_[nt] = chunks_;
  }
};

}  // namespace grainlab::detail
