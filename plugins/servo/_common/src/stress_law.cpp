#include "grainlab/servo/stress_law.hpp"

#include <algorithm>
#include <cmath>

namespace grainlab::servo {

void WallStiffness::measure(const SimState& s) {
  k_.assign(s.walls.size(), 0.0);
  const ContactBatch& b = s.pw;
  for (std::size_t c = 0; c < b.n; ++c)
    if (b.overlap[c] > 0) k_[b.j[c]] += b.kn[c];
}

double WallStiffness::axis(const Walls& w, int axis) const {
  return 0.5 * (wall(w.cell.index[axis][0]) + wall(w.cell.index[axis][1]));
}

double StressLaw::speed(double target, double measured, double area, double stiffness,
                        double dt, double v_max) const {
  const double err = target - measured;  // > 0: too little compression, move inward
  double v = stiffness > 0 ? alpha * err * area / (stiffness * dt)
                           : (err > 0 ? v_max : (err < 0 ? -v_max : 0.0));
  return std::clamp(v, -v_max, v_max);
}

}  // namespace grainlab::servo
