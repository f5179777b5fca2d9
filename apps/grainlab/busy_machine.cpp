// Measured on 2 cores with one held by another process (docs/performance.md, "Threads and
// other processes"): the 18k bench scene, 1,500 steps, 2 threads took 8.0 s with libgomp's
// default spin (about 300,000 spins per barrier wait), 4.3 s with GOMP_SPINCOUNT=100, and
// one thread 4.2-4.3 s; on the idle machine the short spin costs 7 % (2.74 against 2.55 s),
// so it is chosen only when other processes are running at the start. Without a thread
// count given, the run also takes only the cores that are free then (1 thread: 4.1-4.3 s).
#include "busy_machine.hpp"

#include "../../framework/src/scheduler/thread_governor.hpp"  // machine_procs_running

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <string>

namespace grainlab::cli {
namespace {

// The thread count asked for on the command line (-j/--threads N), else OMP_NUM_THREADS,
// else the cores; 0 means OpenMP's default (the cores).
long threads_asked(int argc, char** argv) {
  for (int i = 2; i + 1 < argc; ++i)
    if (!std::strcmp(argv[i], "-j") || !std::strcmp(argv[i], "--threads")) return std::atol(argv[i + 1]);
  for (int i = 2; i < argc; ++i) {
    if (!std::strncmp(argv[i], "--threads=", 10)) return std::atol(argv[i] + 10);
    if (!std::strncmp(argv[i], "-j", 2) && argv[i][2] >= '0' && argv[i][2] <= '9') return std::atol(argv[i] + 2);
  }
  if (const char* n = std::getenv("OMP_NUM_THREADS")) return std::atol(n);
  return 0;
}

bool has(int argc, char** argv, const char* a, const char* b) {
  for (int i = 2; i < argc; ++i)
    if (!std::strcmp(argv[i], a) || !std::strcmp(argv[i], b)) return true;
  return false;
}

}  // namespace

void wait_passively_if_busy(int argc, char** argv) {
  if (argc < 2 || std::strcmp(argv[1], "run") != 0) return;
  if (std::getenv("OMP_WAIT_POLICY") || std::getenv("GOMP_SPINCOUNT")) return;
  const long threads = threads_asked(argc, argv);
  const long cores = sysconf(_SC_NPROCESSORS_ONLN);
  if (threads == 1 || (threads == 0 && cores <= 1)) return;
  // This process included. One sample also catches a process in its last moments (the
  // previous command of a script, an MPI run's teardown): the short spin then cost a whole
  // run 7 % (2.80 s against 2.62 s, the bench right after a LIGGGHTS run). So the others
  // must be there in three samples over 20 ms.
  int running = detail::machine_procs_running();
  for (int k = 0; k < 2 && running > 1; ++k) {
    usleep(10000);
    running = std::min(running, detail::machine_procs_running());
  }
  if (running <= 1) return;
  setenv("GOMP_SPINCOUNT", "100", 1);
  // No thread count asked for: as many threads as cores are free (the results do not
  // depend on it, docs/design.md), else the count asked for with the short spin.
  const long free_cores = std::max(1L, cores - (running - 1));
  const bool fewer = threads == 0 && free_cores < cores;
  if (fewer) setenv("OMP_NUM_THREADS", std::to_string(free_cores).c_str(), 1);
  if (!has(argc, argv, "-q", "--quiet"))
    std::cerr << "[grainlab] " << running - 1 << " other process(es) running: "
              << (fewer ? std::to_string(free_cores) + " OpenMP thread(s) for the free cores, " : std::string("OpenMP "))
              << "threads waiting with a short spin (GOMP_SPINCOUNT=100; set --threads, OMP_WAIT_POLICY or "
                 "GOMP_SPINCOUNT to choose)\n";
  execv("/proc/self/exe", argv);  // on failure: carry on with the default spin
}

}  // namespace grainlab::cli
