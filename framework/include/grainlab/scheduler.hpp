#pragma once
// Runs a resolved experiment: builds the scene and the components, then the stages in order.
#include <string>

#include "grainlab/params.hpp"

namespace grainlab {

class Registry;

struct RunOptions {
  std::string out_dir = "out";
  int threads = 0;             // 0: OpenMP default
  std::string resume;          // checkpoint file to resume from ("" = fresh run)
  bool quiet = false;
};

// Throws InputError (bad input, exit 2) or RunError (run failure, exit 1).
void run_experiment(const json& resolved, const Registry& reg, const RunOptions& opt);

}  // namespace grainlab
