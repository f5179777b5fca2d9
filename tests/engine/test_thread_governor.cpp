// The OpenMP team follows the cores other processes leave free (thread_governor.hpp): the
// decision on samples of the machine, and a real run while another process holds a core.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "../../framework/src/scheduler/thread_governor.hpp"

using grainlab::detail::ThreadChoice;
namespace fs = std::filesystem;

TEST(ThreadChoice, TakesTheCoresOthersLeaveAfterTwoAgreeingSamples) {
  ThreadChoice c(2, 2, 2);
  // (machine's runnable tasks, ours): our two threads and one other process
  EXPECT_EQ(c.sample(3, 2), 2);  // one sample is not enough
  EXPECT_EQ(c.sample(3, 2), 1);  // two agree: one core is free
  EXPECT_EQ(c.sample(2, 1), 1);  // the other still runs
  EXPECT_EQ(c.sample(1, 1), 1);  // it left: wait for a second sample
  EXPECT_EQ(c.sample(1, 1), 2);
}

TEST(ThreadChoice, AShortLivedProcessDoesNotFlipTheTeam) {
  ThreadChoice c(2, 2, 2);
  EXPECT_EQ(c.sample(3, 2), 2);
  EXPECT_EQ(c.sample(2, 2), 2);  // gone by the next sample
  EXPECT_EQ(c.sample(3, 2), 2);  // a new one counts from one again
  EXPECT_EQ(c.sample(2, 2), 2);
}

TEST(ThreadChoice, StaysWithinOneAndTheMaximum) {
  ThreadChoice busy(2, 2, 2);
  for (int k = 0; k < 3; ++k) busy.sample(9, 2);  // many others: still one thread
  EXPECT_EQ(busy.current(), 1);
  ThreadChoice wide(8, 4, 4);  // 8 cores, at most 4 threads, 5 other tasks: 3 free
  wide.sample(9, 4);
  EXPECT_EQ(wide.sample(9, 4), 3);
  for (int k = 0; k < 3; ++k) wide.sample(4, 4);  // idle: back to the maximum, not the cores
  EXPECT_EQ(wide.current(), 4);
  ThreadChoice blind(2, 2, 2);
  for (int k = 0; k < 3; ++k) blind.sample(-1, -1);  // no /proc: keep the team
  EXPECT_EQ(blind.current(), 2);
}

TEST(ThreadChoice, ThisProcessIsSeenRunning) {
  // The sampler reads /proc: the calling thread is running, and so is the machine.
  EXPECT_GE(grainlab::detail::own_threads_running(), 1);
  EXPECT_GE(grainlab::detail::machine_procs_running(), 1);
  EXPECT_GE(grainlab::detail::usable_cores(), 1);
}

// A 2-thread run while other processes spin on all cores but one: the run must drop to one thread
// within about a second (without it, its barriers wait for a descheduled thread) and say so.
// The run must outlast the governor's two agreeing samples (half a second apart) on a fast
// machine too: 8,000 steps took 0.9 s on a Zen 5 core and passed the first sample only, so
// it runs 40,000 steps (about 4 s on one thread there).
TEST(ThreadGovernor, ARunDropsAThreadWhenAnotherProcessTakesACore) {
  if (grainlab::detail::usable_cores() < 2) GTEST_SKIP() << "needs 2 cores";
  const fs::path dir = fs::temp_directory_path() / ("grainlab_governor_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "doc.json") << R"({"experiment": "governor",
    "materials": {"sand": {"E": 1e7, "nu": 0.22, "density": 2670, "restitution": 0.5, "mu_s": 0.5}},
    "walls": {"cuboid": {"lo": [0, 0, 0], "hi": [0.02, 0.02, 0.02], "material": "sand"}},
    "gravity": [0, 0, -9.81],
    "dem": {"dt": 2e-6},
    "components": [{"id": "gen", "plugin": "generator/random_loose", "params": {"count": 1500, "psd": "uniform_1mm"}},
                   {"id": "hertz", "plugin": "contact/hertz_mindlin"}],
    "stages": [{"name": "s", "components": ["gen", "hertz"], "until": {"steps": 40000}}]})";
  // busy loops on all cores but one, for the test's length: one core stays free
  std::vector<pid_t> busy;
  for (int k = 1; k < grainlab::detail::usable_cores(); ++k) {
    const pid_t pid = fork();
    if (pid == 0) {
      volatile unsigned long spin = 0;
      for (;;) spin = spin + 1;
    }
    busy.push_back(pid);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  // OMP_WAIT_POLICY set: the start-up check stays out, libgomp spins as by default
  const std::string cmd = "env OMP_WAIT_POLICY=active GRAINLAB_PLUGIN_PATH=" GRAINLAB_TEST_PLUGIN_DIR " " GRAINLAB_BINARY_DIR
                          "/bin/grainlab run " + (dir / "doc.json").string() + " --threads 2 --out " +
                          (dir / "out").string() + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string text;
  char buf[4096];
  while (std::size_t n = fread(buf, 1, sizeof buf, p)) text.append(buf, n);
  const int st = pclose(p);
  for (const pid_t pid : busy) {
    kill(pid, SIGKILL);
    waitpid(pid, nullptr, 0);
  }
  ASSERT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 0) << text;
  EXPECT_NE(text.find("other task(s) running: 1 OpenMP thread(s) from step"), std::string::npos) << text;
  EXPECT_NE(text.find("OpenMP threads "), std::string::npos) << text;  // the stage's summary
  fs::remove_all(dir);
}
