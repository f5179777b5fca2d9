#pragma once
// `grainlab sweep` and the internal `grainlab sweep-task` (docs/sweeps.md).
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "slurm_submit.hpp"

namespace grainlab {
class Registry;
}

namespace grainlab::cli {

struct SweepArgs {
  std::string file, out, task_dir;
  std::vector<std::string> sets;
  int jobs = 0, threads = -1;  // 0 / -1: from the sweep block, else the defaults
  long task_index = -1;
  bool dry_run = false, quiet = false, slurm = false, wait = false, status = false;
  SlurmOptions slurm_flags;
  CLI::App* sweep = nullptr;
  CLI::App* task = nullptr;
};

void add_sweep_commands(CLI::App& app, SweepArgs& a);
// Exit code: 0 all variants done, 1 any failed or interrupted, 3 (--status) some pending;
// bad input throws InputError (exit 2 in main).
int run_sweep_command(const SweepArgs& a, const Registry& reg);
int run_sweep_task(const SweepArgs& a);

}  // namespace grainlab::cli
