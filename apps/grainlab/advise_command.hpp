#pragma once
// grainlab advise FILE: the scene's time scales per stage, what each component says of
// them, the guards a run would trip, and the cheapest model set the stability map and the
// speed-accuracy sweeps support (docs/speed-accuracy.md).
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace grainlab {
class Registry;
}

namespace grainlab::cli {

struct AdviseArgs {
  CLI::App* command = nullptr;
  std::string file, resume;
  std::vector<std::string> sets;
};

void add_advise_command(CLI::App& app, AdviseArgs& a);
// Exit code: 0 nothing unstable, 1 a guard would stop the run (it is printed).
int run_advise_command(const AdviseArgs& a, const Registry& reg);

}  // namespace grainlab::cli
