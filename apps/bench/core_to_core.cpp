// core_to_core: what a cache line costs to move from one CPU to another, the price the
// force pass pays at the boundary between two threads' particles (docs/performance.md,
// "Where the second thread loses"). Two threads, pinned to two CPUs:
//   latency   one atomic word bounced between them: ns one way (a round trip / 2)
//   streamed  a 256 KiB buffer the other CPU has just written, read here in order: ns a
//             64-byte line (what hardware prefetch makes of a bulk copy)
// Medians of 7 trials. On a virtual machine the two vCPUs may sit on one core complex or
// on two; the figures tell which, and they change when the host moves the vCPUs.
//
//   core_to_core [cpu_a cpu_b]     (default 0 1)
#include <pthread.h>
#include <sched.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <thread>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;

bool pin(int cpu) {
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  return pthread_setaffinity_np(pthread_self(), sizeof(set), &set) == 0;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

struct alignas(64) Line {
  std::atomic<std::uint64_t> word{0};
};

// ns one way: `rounds` round trips of one line
double latency(int a, int b, int rounds) {
  Line line;
  std::thread other([&] {
    pin(b);
    for (std::uint64_t i = 0; i < std::uint64_t(rounds); ++i) {
      while (line.word.load(std::memory_order_acquire) != 2 * i + 1) {}
      line.word.store(2 * i + 2, std::memory_order_release);
    }
  });
  pin(a);
  const auto t0 = Clock::now();
  for (std::uint64_t i = 0; i < std::uint64_t(rounds); ++i) {
    line.word.store(2 * i + 1, std::memory_order_release);
    while (line.word.load(std::memory_order_acquire) != 2 * i + 2) {}
  }
  const double s = std::chrono::duration<double>(Clock::now() - t0).count();
  other.join();
  return s / rounds / 2 * 1e9;
}

// ns a line: CPU b writes the buffer, CPU a then reads it through, `rounds` times
double streamed(int a, int b, int rounds) {
  constexpr std::size_t kBytes = 256 * 1024, kDoubles = kBytes / sizeof(double);
  std::vector<double> buf(kDoubles, 1.0);
  Line turn;  // odd: b's turn to write, even: a's turn to read
  double sink = 0, seconds = 0;
  std::thread other([&] {
    pin(b);
    for (std::uint64_t i = 0; i < std::uint64_t(rounds); ++i) {
      while (turn.word.load(std::memory_order_acquire) != 2 * i + 1) {}
      for (std::size_t k = 0; k < kDoubles; ++k) buf[k] = double(i + k);
      turn.word.store(2 * i + 2, std::memory_order_release);
    }
  });
  pin(a);
  for (std::uint64_t i = 0; i < std::uint64_t(rounds); ++i) {
    turn.word.store(2 * i + 1, std::memory_order_release);
    while (turn.word.load(std::memory_order_acquire) != 2 * i + 2) {}
    const auto t0 = Clock::now();
    double s = 0;
    for (std::size_t k = 0; k < kDoubles; k += 8) s += buf[k];  // one read a line
    seconds += std::chrono::duration<double>(Clock::now() - t0).count();
    sink += s;
  }
  other.join();
  if (sink == -1) std::puts("");  // keeps the reads
  return seconds / rounds / (kBytes / 64) * 1e9;
}

}  // namespace

int main(int argc, char** argv) {
  const int a = argc > 2 ? std::atoi(argv[1]) : 0, b = argc > 2 ? std::atoi(argv[2]) : 1;
  if (!pin(a)) {
    std::fprintf(stderr, "core_to_core: cannot pin to CPU %d (fewer CPUs?)\n", a);
    return 2;
  }
  std::vector<double> lat, str;
  for (int t = 0; t < 7; ++t) {
    lat.push_back(latency(a, b, 100000));
    str.push_back(streamed(a, b, 200));
  }
  std::printf("core-to-core (CPU %d <-> %d): latency %.0f ns one way (%.0f-%.0f), streamed %.1f ns a line (%.1f-%.1f)\n",
              a, b, median(lat), *std::min_element(lat.begin(), lat.end()), *std::max_element(lat.begin(), lat.end()),
              median(str), *std::min_element(str.begin(), str.end()), *std::max_element(str.begin(), str.end()));
  return 0;
}
