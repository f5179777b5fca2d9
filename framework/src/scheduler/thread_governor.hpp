#pragma once
// The OpenMP team follows the cores that other processes leave free, during the run.
//
// libgomp's threads spin at every barrier, and a step has several. When another process
// takes one of the cores a 2-thread run was using, each barrier waits for a descheduled
// thread: the run goes from ~1,000 to ~15 steps/s (measured on the 18k paper scene, 2
// cores, a compile job started mid-run; docs/performance.md, "Threads and other
// processes"). The start-up check (apps/grainlab/busy_machine.cpp) sees only the machine
// at the start; this one looks twice a second and changes the team size between steps.
// The results do not depend on the team size (every reduction has a fixed order,
// Engine.ResultsDoNotDependOnThreadCount), so a change costs nothing in reproducibility
// (Scheduler.ThreadChangesMidRunChangeNoBit).
#include <cstdint>
#include <functional>
#include <string>

namespace grainlab::detail {

// The decision alone, fed with samples: the runnable tasks of the machine and the runnable
// threads of this process. It takes the cores the others leave (at least 1, at most
// max_threads), and moves only when two samples in a row agree on a new size, so a
// short-lived process (a shell command, a compiler's link step) does not flip the team.
class ThreadChoice {
 public:
  ThreadChoice(int cores, int max_threads, int start);
  // Returns the team size to use from now on.
  int sample(int procs_running, int own_running);
  int current() const { return current_; }

 private:
  int cores_, max_, current_;
  int pending_ = 0, agreeing_ = 0;
};

class ThreadGovernor {
 public:
  // max_threads: the most the run may use (--threads, else OpenMP's default). adapt: follow
  // the free cores (off: --fixed-threads). alternate_every > 0 (tests only): switch between
  // 1 and max_threads every that many steps instead of sampling the machine.
  ThreadGovernor(int max_threads, bool adapt, std::int64_t alternate_every,
                 std::function<void(const std::string&)> log);
  ~ThreadGovernor();  // gives the caller back the thread count it had
  ThreadGovernor(const ThreadGovernor&) = delete;
  ThreadGovernor& operator=(const ThreadGovernor&) = delete;
  void stage_begin();
  void tick(std::int64_t step);  // after each step
  // Over the stage so far: steps per thread, averaged; and how often the size changed.
  double mean_threads() const;
  int changes() const { return changes_; }
  int max_threads() const { return max_; }

 private:
  void set(int n, std::int64_t step, int others);
  int before_;  // the caller's omp_get_max_threads()
  int max_;
  bool adapt_;
  std::int64_t alternate_every_;
  std::function<void(const std::string&)> log_;
  ThreadChoice choice_;
  double next_sample_ = 0;  // seconds on the steady clock
  std::int64_t steps_ = 0, thread_steps_ = 0;
  int changes_ = 0, logged_ = 0;
};

// Runnable tasks on the machine (/proc/stat procs_running) and of this process
// (/proc/self/task/*/stat in state R); -1 when /proc cannot be read.
int machine_procs_running();
int own_threads_running();
// The cores this process may run on (its affinity mask: taskset, Slurm, cgroups).
int usable_cores();

}  // namespace grainlab::detail
