#pragma once
// The stress-servo law shared by every stress-controlled wall pair (docs/servos.md):
//
//   v = alpha * (sigma_target - sigma) * A / (K * dt),   |v| <= v_max
//
// K is the normal stiffness the wall feels now, the sum of the secant kn of its touching
// contacts (written by the normal contact model into s.pw.kn), averaged over the axis' two
// walls. If the assembly behind the wall were rigid, one step would remove the fraction
// alpha of the stress error; the real assembly is softer, so the true per-step correction is
// smaller and the loop cannot overshoot for alpha < 1 (YADE's TriaxialStressController and
// PFC's servo use the same idea). With no contact (K = 0) the wall moves at v_max.
#include <vector>

#include "grainlab/state.hpp"

namespace grainlab::servo {

// Sum of kn over the touching contacts of each wall (index as s.walls.list).
class WallStiffness {
 public:
  void measure(const SimState& s);
  double wall(std::size_t w) const { return w < k_.size() ? k_[w] : 0.0; }
  // The mean of the axis' two cell walls.
  double axis(const Walls& w, int axis) const;
 private:
  std::vector<double> k_;
};

struct StressLaw {
  double alpha = 0.1;
  // Inward wall speed (m/s) for both walls of an axis.
  double speed(double target, double measured, double area, double stiffness, double dt,
               double v_max) const;
};

}  // namespace grainlab::servo
