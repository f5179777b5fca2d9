#pragma once
// Slurm: the job-array script (one array task per variant not yet done, each running
// `grainlab sweep-task DIR <index>`), sbatch, and squeue's view of a recorded job.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <grainlab/params.hpp>

namespace grainlab::cli {

namespace fs = std::filesystem;

struct SlurmOptions {
  std::string partition, time, mem;
  int cpus_per_task = 0;  // 0: not given
  std::vector<std::string> extra;
};

// sweep.slurm from the document, then the command-line flags over it.
SlurmOptions merge_slurm(const json& from_sweep, const SlurmOptions& flags);
// DIR/slurm/sweep.sbatch; returns its path.
fs::path write_sbatch(const fs::path& dir, const std::string& name, const std::vector<std::size_t>& indices,
                      const SlurmOptions& opt, const fs::path& exe);
// `sbatch --parsable SCRIPT`: the job id; RunError with sbatch's output when it fails.
// The job script of the sweep's shared stages (sweep-task DIR -1).
fs::path write_shared_sbatch(const fs::path& dir, const std::string& name, const SlurmOptions& opt, const fs::path& exe);
std::string sbatch_submit(const fs::path& script);
bool have_squeue();
// Array task id -> state (PENDING, RUNNING, ...) of the job's tasks still in the queue.
// squeue may list finished tasks too (COMPLETED, FAILED, ... while MinJobAge lasts).
std::map<long, std::string> squeue_tasks(const std::string& job);
// PENDING, RUNNING, CONFIGURING, COMPLETING, SUSPENDED, REQUEUED, RESIZING ...: not finished.
bool task_active(const std::string& state);

}  // namespace grainlab::cli
