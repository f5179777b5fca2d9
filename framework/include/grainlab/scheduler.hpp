#pragma once
// Runs a resolved experiment: builds the scene and the components, then the stages in order.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "grainlab/component.hpp"
#include "grainlab/params.hpp"

namespace grainlab {

class Registry;

// What a stage's start says about the scene, for `grainlab advise`: its time scales, the
// components' verdicts on them (lines that begin with "advice: " inform, the others warn)
// and the guards that would stop it (a time step or coupling interval past its limit).
struct StageProbe {
  std::size_t index = 0;
  std::string stage;
  std::size_t particles = 0;
  std::vector<TimeScale> scales;
  std::vector<std::string> verdicts;  // "<component id> (<plugin>): <line>"
  std::vector<std::string> unstable;  // the guards' messages
  std::string not_judged;             // why a component could not begin the stage here
};

struct RunOptions {
  std::string out_dir = "out";
  int threads = 0;             // 0: OpenMP default; the most the run uses
  // Fewer threads while other processes hold cores, back up when they leave (sampled twice
  // a second; the results do not depend on it). false: --fixed-threads.
  bool adapt_threads = true;
  std::int64_t alternate_threads_every = 0;  // tests: switch 1 <-> threads every N steps
  std::string resume;          // checkpoint file to resume from ("" = fresh run)
  // A resume refuses an experiment whose physics differs from the checkpoint's
  // (docs/reliability.md) unless every difference lies at or below one of these pointers,
  // or allow_changes is set: deliberate changes (a sweep's variants name theirs).
  std::vector<std::string> allow_changed;
  bool allow_changes = false;
  bool quiet = false;
  // Mid-stage checkpoints at these run steps ("on request"; SIGUSR1 asks for one too, and
  // Ctrl-C writes one before it stops). Resuming from one continues the stage.
  std::vector<std::int64_t> checkpoint_at_steps;
  // Probe: every stage is set up and judged (on_probe called with it) but takes no step;
  // a guard that would stop the run is reported instead of thrown. Without --resume the
  // later stages are judged on the generated packing, not on the consolidated one.
  bool probe_only = false;
  std::function<void(const StageProbe&)> on_probe;
};

// Throws InputError (bad input, exit 2) or RunError (run failure, exit 1).
void run_experiment(const json& resolved, const Registry& reg, const RunOptions& opt);

}  // namespace grainlab
