#pragma once
// One DEM step's order, defined here once: the scheduler's runs, the test rigs and
// DemEngine::step() all step through a Stepper. Between the engine's own parts of each
// phase (component.hpp, Phase) it runs the actions added for that phase, in the order added.
#include <array>
#include <functional>
#include <vector>

#include "grainlab/component.hpp"
#include "grainlab/dem_engine.hpp"

namespace grainlab {

class Stepper {
 public:
  using Action = std::function<void(SimState&)>;
  // unchanged_between_steps: the caller changes nothing of the particles between two
  // step() calls (the scheduler's loop: its snapshots and checkpoints only read them).
  // Then, while no action after the kick may change them either and none runs before the
  // forces, a step's first half kick and drift wait for its force pass
  // (DemEngine::initial_integrate; the same bits, one pass over the particles fewer).
  Stepper(DemEngine& engine, SimState& s, bool unchanged_between_steps = false)
      : engine_(engine), s_(s), back_to_back_(unchanged_between_steps) {}
  // changes_particles: the action may change the particles' positions, velocities, spins
  // or loads. Leave it for a component's own hook; the scheduler's servos, metrics and
  // sinks only read them (component.hpp), and say false.
  void add(Phase phase, Action action, bool changes_particles = true) {
    if (changes_particles && (phase == Phase::final_integrate || phase == Phase::end_of_step))
      changed_after_kick_ = true;
    actions_[std::size_t(phase)].push_back(std::move(action));
  }
  void clear() {
    for (auto& a : actions_) a.clear();
    changed_after_kick_ = kicked_ = false;
  }
  // Whether an action after the kick may change the particles (and so their velocities
  // after it: the scheduler's kinetic-energy metric then takes a pass of its own).
  bool may_change_after_kick() const { return changed_after_kick_; }
  // initial_integrate, post_integrate (neighbours), pre_force, forces, post_force,
  // final_integrate, end_of_step (health check first).
  void step();

 private:
  void run(Phase p) { for (auto& a : actions_[std::size_t(p)]) a(s_); }
  DemEngine& engine_;
  SimState& s_;
  std::array<std::vector<Action>, kPhases> actions_;
  const bool back_to_back_;
  bool changed_after_kick_ = false;  // an action after the kick may change the particles
  bool kicked_ = false;              // this Stepper's last step ended in the fused kick
};

}  // namespace grainlab
