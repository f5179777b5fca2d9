#include "thread_governor.hpp"

#include <omp.h>
#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace grainlab::detail {

ThreadChoice::ThreadChoice(int cores, int max_threads, int start)
    : cores_(std::max(1, cores)), max_(std::max(1, max_threads)),
      current_(std::clamp(start, 1, std::max(1, max_threads))) {}

int ThreadChoice::sample(int procs_running, int own_running) {
  if (procs_running < 0 || own_running < 0) return current_;  // no /proc: keep what we have
  const int others = std::max(0, procs_running - own_running);
  const int want = std::clamp(cores_ - others, 1, max_);
  if (want == current_) {
    agreeing_ = 0;
  } else if (want == pending_) {
    if (++agreeing_ >= 2) {
      current_ = want;
      agreeing_ = 0;
    }
  } else {
    pending_ = want;
    agreeing_ = 1;
  }
  return current_;
}

int machine_procs_running() {
  std::ifstream in("/proc/stat");
  std::string key;
  long value = 0;
  while (in >> key) {
    if (key == "procs_running" && in >> value) return int(value);
    in.ignore(1 << 20, '\n');
  }
  return -1;
}

int own_threads_running() {
  std::error_code ec;
  int n = 0;
  for (const auto& task : std::filesystem::directory_iterator("/proc/self/task", ec)) {
    std::ifstream in(task.path() / "stat");
    std::string line;
    if (!std::getline(in, line)) continue;
    // "tid (comm) S ...": the state follows the last ')' (comm may hold spaces or ')')
    const auto close = line.rfind(')');
    if (close != std::string::npos && close + 2 < line.size() && line[close + 2] == 'R') ++n;
  }
  return ec ? -1 : n;
}

int usable_cores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
  return int(std::max(1L, sysconf(_SC_NPROCESSORS_ONLN)));
}

namespace {
double now_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
constexpr double kSampleEvery = 0.5;  // s: reacts within ~1 s (two agreeing samples)
constexpr int kLoggedChanges = 4;     // per run; later changes only in the stage summary
}  // namespace

ThreadGovernor::ThreadGovernor(int max_threads, bool adapt, std::int64_t alternate_every,
                               std::function<void(const std::string&)> log)
    : before_(omp_get_max_threads()), max_(std::max(1, max_threads)), adapt_(adapt && max_threads > 1),
      alternate_every_(alternate_every), log_(std::move(log)),
      choice_(usable_cores(), max_, max_) {
  omp_set_num_threads(max_);
}

ThreadGovernor::~ThreadGovernor() { omp_set_num_threads(before_); }

void ThreadGovernor::stage_begin() {
  steps_ = thread_steps_ = 0;
  changes_ = 0;
  next_sample_ = now_seconds() + kSampleEvery;
}

void ThreadGovernor::set(int n, std::int64_t step, int others) {
  const int before = omp_get_max_threads();
  if (n == before) return;
  omp_set_num_threads(n);
  ++changes_;
  if (alternate_every_ > 0 || logged_ >= kLoggedChanges) return;
  ++logged_;
  std::ostringstream o;
  if (n < before)
    o << others << " other task(s) running: " << n << " OpenMP thread(s) from step " << step
      << " (at most " << max_ << "; --fixed-threads keeps " << max_ << ")";
  else
    o << "cores free again: " << n << " OpenMP thread(s) from step " << step;
  if (logged_ == kLoggedChanges) o << "; further changes are counted in each stage's summary";
  log_(o.str());
}

void ThreadGovernor::tick(std::int64_t step) {
  ++steps_;
  thread_steps_ += omp_get_max_threads();
  if (alternate_every_ > 0) {
    if (step % alternate_every_ == 0) set(omp_get_max_threads() == max_ ? 1 : max_, step, 0);
    return;
  }
  if (!adapt_ || (steps_ & 15) != 0) return;  // the clock every 16 steps is enough
  const double t = now_seconds();
  if (t < next_sample_) return;
  next_sample_ = t + kSampleEvery;
  const int procs = machine_procs_running(), own = own_threads_running();
  const int n = choice_.sample(procs, own);
  set(n, step, std::max(0, procs - own));
}

double ThreadGovernor::mean_threads() const {
  return steps_ > 0 ? double(thread_steps_) / double(steps_) : double(omp_get_max_threads());
}

}  // namespace grainlab::detail
