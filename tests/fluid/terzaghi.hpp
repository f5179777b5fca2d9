#pragma once
// Terzaghi's one-dimensional consolidation (1943), the reference of both field solvers'
// cores: a layer of drainage length H drained at z = 0 and sealed at z = H, uniform excess
// pressure p0 at t = 0, T = c_v t / H^2:
//     p / p0 = sum_m 2 / M sin(M z / H) exp(-M^2 T),   M = pi (2 m + 1) / 2,
//     U = 1 - mean p / p0 = 1 - sum_m 2 / M^2 exp(-M^2 T).
// 400 terms: the first neglected one is below 1e-300 for T >= 1e-4.
#include <cmath>
#include <numbers>

namespace grainlab::test {

inline double terzaghi_p(double z_over_H, double T) {
  double p = 0;
  for (int m = 0; m < 400; ++m) {
    const double M = std::numbers::pi * (2 * m + 1) / 2;
    p += 2 / M * std::sin(M * z_over_H) * std::exp(-M * M * T);
  }
  return p;
}

inline double terzaghi_U(double T) {
  double s = 0;
  for (int m = 0; m < 400; ++m) {
    const double M = std::numbers::pi * (2 * m + 1) / 2;
    s += 2 / (M * M) * std::exp(-M * M * T);
  }
  return 1 - s;
}

}  // namespace grainlab::test
