#pragma once
// A sum of doubles that does not depend on their order: each value is added exactly, as an
// integer multiple of 2^-1074, into 32-bit limbs (held in 64-bit integers, carries
// deferred), and the exact total is turned into a double in one fixed way. A total over the
// particles (their solid volume, their mass) is then the same whatever order they are in
// memory: the spatial sort reorders them, so a run resumed inside a stage, whose order is
// the checkpoint's, would otherwise get other last bits than the run that went on.
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace grainlab {

class ExactSum {
 public:
  void add(double x) {
    if (x == 0 || !std::isfinite(x)) {
      if (!std::isfinite(x)) nonfinite_ += x;
      return;
    }
    std::uint64_t bits;
    std::memcpy(&bits, &x, sizeof bits);
    const bool negative = bits >> 63;
    const int biased = int((bits >> 52) & 0x7ff);
    std::uint64_t m = bits & ((std::uint64_t(1) << 52) - 1);
    if (biased > 0) m |= std::uint64_t(1) << 52;
    // x = m * 2^(pos - 1074), pos >= 0
    const int pos = biased > 0 ? biased - 1 : 0;
    const int limb = pos / 32, shift = pos % 32;
    // m << shift has at most 85 bits: three 32-bit pieces
    const unsigned __int128 v = static_cast<unsigned __int128>(m) << shift;
    for (int k = 0; k < 3; ++k) {
      const std::int64_t piece = std::int64_t(std::uint64_t(v >> (32 * k)) & 0xffffffffu);
      limbs_[limb + k] += negative ? -piece : piece;
    }
    if (++pending_ == kNormaliseEvery) normalise();
  }

  // The exact total, rounded in one fixed way (the limbs are canonical after normalise).
  double value() {
    if (nonfinite_ != 0 || std::isnan(nonfinite_)) return nonfinite_;
    normalise();
    double out = 0;
    for (int k = kLimbs - 1; k >= 0; --k)
      if (limbs_[k] != 0) out += std::ldexp(double(limbs_[k]), 32 * k - 1074);
    return out;
  }

 private:
  static constexpr int kLimbs = 70;  // 2^-1074 .. 2^1024 and the carries above
  static constexpr int kNormaliseEvery = 1 << 30;  // pieces < 2^32: no int64 overflow
  void normalise() {
    for (int k = 0; k + 1 < kLimbs; ++k) {
      const std::int64_t carry = limbs_[k] >> 32;  // floor division by 2^32
      limbs_[k] -= carry * (std::int64_t(1) << 32);
      limbs_[k + 1] += carry;
    }
    pending_ = 0;
  }
  std::array<std::int64_t, kLimbs> limbs_{};
  int pending_ = 0;
  double nonfinite_ = 0;
};

}  // namespace grainlab
