#include "grainlab/stepper.hpp"

#include <limits>

namespace grainlab {

void Stepper::step() {
  engine_.initial_integrate();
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
