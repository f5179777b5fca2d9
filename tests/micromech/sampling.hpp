#pragma once
// Standard errors of tensor estimators, computed from the sample itself: a tolerance of
// k standard errors is then a statement about sampling error, not a tuned number.
#include <cmath>
#include <vector>

#include "grainlab/micromech/tensors.hpp"

namespace synth {

using grainlab::micromech::Mat3;

// Accumulates per-contact 3x3 terms z_c and gives, per component, std(z)/sqrt(N): the
// standard error of the sample mean of z.
class TensorSE {
 public:
  void add(const Mat3& z) {
    ++n_;
    s_ += z;
    s2_ += z.cwiseProduct(z);
  }
  Mat3 se() const {
    const double n = double(n_);
    const Mat3 m = s_ / n;
    const Mat3 var = (s2_ / n - m.cwiseProduct(m)).cwiseMax(0.0);
    return (var / n).cwiseSqrt();
  }
  // Standard error of the deviatoric coefficient's estimate near zero: a_d^2 = (3/2) a:a,
  // so E[a_d^2] = (3/2) sum_ij SE_ij^2 when the true tensor is zero.
  double ad_scale() const { return std::sqrt(1.5 * se().cwiseProduct(se()).sum()); }
 private:
  std::size_t n_ = 0;
  Mat3 s_ = Mat3::Zero(), s2_ = Mat3::Zero();
};

}  // namespace synth
