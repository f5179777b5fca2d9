// servo/wall_force: moves a named wall along its normal until the grains push on it with a
// target force (the role of LIGGGHTS' fix mesh/surface/stress/servo, for planes or any wall
// of the scene; one component per wall). Each step the wall moves by the fraction `alpha`
// of the gap to the target, measured in its contacts' stiffness:
//     v = alpha (F_target - F_el) / (k_w dt),   |v| <= max_speed,
// with k_w the sum of its contacts' normal stiffness kn and F_el = sum kn d_n their elastic
// normal force (at rest, the whole force the grains push the wall with). Not the total
// force: its dashpot part answers the wall's own speed at once (gamma v, up to 50 times
// k v dt for a grain between two planes), which would turn the law into an oscillator. A
// wall without contacts approaches at max_speed. alpha < 1 relaxes the force within
// ~1/alpha steps whatever the stiffness, so one setting serves soft and stiff samples.
#include <algorithm>
#include <cmath>
#include <string>

#include "grainlab/errors.hpp"
#include "grainlab/number_text.hpp"
#include "grainlab/plugin.hpp"

namespace grainlab::servo {

class WallForce final : public Servo {
 public:
  void setup(Setup& su) override {
    pointer_ = su.pointer;
    name_ = su.params.str("wall");
    target_ = su.params.num("force");
    alpha_ = su.params.num("alpha");
    max_speed_ = su.params.num("max_speed");
  }
  void stage_begin(SimState& s) override {
    index_ = -1;
    for (std::size_t w = 0; w < s.walls.size(); ++w)
      if (s.walls.list[w].name == name_) index_ = int(w);
    if (index_ < 0) {
      std::string known;
      for (const Wall& w : s.walls.list) known += (known.empty() ? "" : ", ") + w.name;
      throw InputError(pointer_ + "/params/wall: no wall named '" + name_ + "'; walls: " +
                       (known.empty() ? "(none)" : known));
    }
    if (s.walls.list[std::size_t(index_)].prescribed)
      throw InputError(pointer_ + "/params/wall: wall '" + name_ + "' has a prescribed velocity or angular_velocity "
                       "(/walls/planes); a servo cannot move it too: remove one of the two");
    publish(s);
  }
  void stage_end(SimState& s) override {
    if (index_ >= 0) s.walls.list[std::size_t(index_)].speed = 0;
  }
  void control(SimState& s, const StressReader&) override {
    // the wall's contact stiffness, from the last step's wall contacts
    const ContactBatch& b = s.pw;
    double k = 0, F = 0;
    for (std::size_t c = 0; c < b.n; ++c)
      if (b.j[c] == std::uint32_t(index_)) {
        k += b.kn[c];
        F += b.kn[c] * b.overlap[c];
      }
    Wall& wall = s.walls.list[std::size_t(index_)];
    held_ = F;
    const double v = k > 0 ? alpha_ * (target_ - F) / (k * s.dt) : max_speed_;
    if (!std::isfinite(v))
      throw RunError(pointer_ + ": wall '" + wall.name + "' got a non-finite speed (force " + number_text(F) +
                     " N, contact stiffness " + number_text(k) + " N/m)");
    wall.speed = std::clamp(v, -max_speed_, max_speed_);
    publish(s);
  }

 private:
  // The force the law holds (F_el of the last step; at rest the whole push), and its error.
  void publish(SimState& s) const {
    const Wall& wall = s.walls.list[std::size_t(index_)];
    s.metrics["wall_normal_force_" + wall.name] = held_;
    s.metrics["wall_force_error_" + wall.name] = held_ - target_;
  }

  std::string pointer_, name_;
  int index_ = -1;
  double target_ = 0, alpha_ = 0.05, max_speed_ = 0, held_ = 0;
};

}  // namespace grainlab::servo

static grainlab::PluginInfo info() {
  using grainlab::P;
  using grainlab::ParamType;
  return grainlab::make_plugin<grainlab::servo::WallForce>(
      "servo/wall_force", "1.0",
      "Moves a named wall (a plane or a cell wall) along its normal until the grains push on it with "
      "a target normal force: v = alpha (F_target - F_el) / (k_w dt), capped at max_speed, k_w the wall's "
      "contact stiffness sum kn and F_el = sum kn d_n their elastic normal force; a wall without contacts "
      "approaches at max_speed. Publishes "
      "wall_normal_force_<wall> (the elastic push the law holds, against the wall's normal: positive; at rest the whole push) and "
      "wall_force_error_<wall> (that minus the target).",
      {P("wall", ParamType::String, "", "name of the wall it moves"),
       P("force", ParamType::Number, "N", "target normal force of the grains on the wall (pushing: > 0)")
           .min(0),
       P("alpha", ParamType::Number, "1",
         "fraction of the force gap closed per step (the force settles in ~1/alpha steps; above ~0.5 it "
         "overshoots)")
           .def(0.05)
           .min(0, true)
           .max(1),
       P("max_speed", ParamType::Number, "m/s", "largest wall speed").min(0, true)});
}
GRAINLAB_PLUGIN(info)
