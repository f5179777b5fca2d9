#pragma once
// OpenMP threads that spin at barriers collapse when another process holds a core.
namespace grainlab::cli {

// For `grainlab run` with more than one thread on a machine where other processes are
// runnable: re-executes itself with a short barrier spin (GOMP_SPINCOUNT=100) and, when no
// thread count was given, OMP_NUM_THREADS = the free cores, since libgomp reads its
// environment once, when it loads. No-op when the user chose a wait policy
// (OMP_WAIT_POLICY or GOMP_SPINCOUNT set), for one thread, or on an idle machine.
void wait_passively_if_busy(int argc, char** argv);

}  // namespace grainlab::cli
