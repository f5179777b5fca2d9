#pragma once
// Runs sweep variants as child processes `grainlab run DIR/<folder>/experiment.json --out
// DIR/<folder> --threads T --quiet` (fork/exec, wait4 for the max RSS), writing each one's
// status.json. The local pool and the Slurm array task (sweep-task) share this code.
#include <filesystem>
#include <string>
#include <vector>

#include <grainlab/params.hpp>

namespace grainlab::cli {

namespace fs = std::filesystem;

struct RunnerOptions {
  fs::path exe;  // this grainlab executable
  fs::path dir;  // the sweep output folder
  int threads = 1;
  int jobs = 1;
  bool quiet = false;
  fs::path resume;  // a checkpoint every variant resumes from (the sweep's shared stages)
};

struct PoolResult {
  int failed = 0;
  bool interrupted = false;
};

// Runs the manifest entries in `todo` (at most opt.jobs at once); entries already done are
// skipped with a progress line. SIGINT/SIGTERM are forwarded to the children as SIGINT
// (they checkpoint and exit 1); no new variant starts after one. At most 256 run at once.
PoolResult run_pool(const json& manifest, const std::vector<std::size_t>& todo, const RunnerOptions& opt);

}  // namespace grainlab::cli
