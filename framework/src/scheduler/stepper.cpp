#include "grainlab/stepper.hpp"

#include <limits>

namespace grainlab {

void Stepper::step() {
  // the kick and drift wait for the force pass when nothing can have changed the particles
  // since the last step's pass, and nothing comes between them but the neighbour check
  auto none = [&](Phase p) { return actions_[std::size_t(p)].empty(); };
  const bool defer = back_to_back_ && kicked_ && !changed_after_kick_ &&
                     none(Phase::initial_integrate) && none(Phase::post_integrate) &&
                     none(Phase::pre_force);
  kicked_ = false;
  engine_.initial_integrate(defer);
  run(Phase::initial_integrate);
  engine_.update_neighbours();
  run(Phase::post_integrate);
  run(Phase::pre_force);
  // Nothing between the force pass and the health check: the kick and the scan's tests
  // happen in the pass, chunk by chunk (two passes over the particles fewer).
  bool scanned = false;
  if (actions_[std::size_t(Phase::post_force)].empty()) {
    scanned = actions_[std::size_t(Phase::final_integrate)].empty();
    engine_.compute_forces_and_kick(scanned);
    kicked_ = true;
  } else {
    engine_.compute_forces();
    run(Phase::post_force);
    engine_.final_integrate();
  }
  run(Phase::final_integrate);
  engine_.check_health(scanned);
  run(Phase::end_of_step);
}

double Component::max_time_step(const SimState&) const {
  return std::numeric_limits<double>::infinity();
}

const char* phase_name(Phase p) {
  switch (p) {
    case Phase::initial_integrate: return "initial_integrate";
    case Phase::post_integrate: return "post_integrate";
    case Phase::pre_force: return "pre_force";
    case Phase::post_force: return "post_force";
    case Phase::final_integrate: return "final_integrate";
    case Phase::end_of_step: return "end_of_step";
  }
  return "?";
}

}  // namespace grainlab
