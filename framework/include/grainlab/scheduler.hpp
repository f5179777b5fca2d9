#pragma once
// Runs a resolved experiment: builds the scene and the components, then the stages in order.
#include <cstdint>
#include <string>
#include <vector>

#include "grainlab/params.hpp"

namespace grainlab {

class Registry;

struct RunOptions {
  std::string out_dir = "out";
  int threads = 0;             // 0: OpenMP default
  std::string resume;          // checkpoint file to resume from ("" = fresh run)
  bool quiet = false;
  // Mid-stage checkpoints at these run steps ("on request"; SIGUSR1 asks for one too, and
  // Ctrl-C writes one before it stops). Resuming from one continues the stage.
  std::vector<std::int64_t> checkpoint_at_steps;
};

// Throws InputError (bad input, exit 2) or RunError (run failure, exit 1).
void run_experiment(const json& resolved, const Registry& reg, const RunOptions& opt);

}  // namespace grainlab
