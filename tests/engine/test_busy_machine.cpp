// grainlab run on a machine where another process holds a core (docs/performance.md,
// "Threads and other processes"): without a thread count it takes only the free cores and
// waits with a short spin, said on stderr; with a wait policy chosen it leaves OpenMP alone.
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

namespace fs = std::filesystem;

namespace {

std::string run_cli(const std::string& env, const fs::path& doc, const fs::path& out) {
  const std::string cmd = "env -u OMP_NUM_THREADS " + env + " GRAINLAB_PLUGIN_PATH=" GRAINLAB_TEST_PLUGIN_DIR " " +
                          GRAINLAB_BINARY_DIR "/bin/grainlab run " + doc.string() + " --out " + out.string() + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string text;
  char buf[4096];
  while (std::size_t n = fread(buf, 1, sizeof buf, p)) text.append(buf, n);
  const int st = pclose(p);
  EXPECT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 0) << text;
  return text;
}

}  // namespace

TEST(BusyMachine, ARunTakesTheFreeCoresWhenAnotherProcessHoldsOne) {
  const fs::path dir = fs::temp_directory_path() / ("grainlab_busy_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "doc.json") << R"({"experiment": "busy",
    "materials": {"sand": {"E": 1e7, "nu": 0.22, "density": 2670, "restitution": 0.5, "mu_s": 0.5}},
    "walls": {"cuboid": {"lo": [0, 0, 0], "hi": [0.01, 0.01, 0.01], "material": "sand"}},
    "dem": {"dt": 2e-6},
    "components": [{"id": "gen", "plugin": "generator/random_loose", "params": {"count": 50, "psd": "uniform_1mm"}},
                   {"id": "hertz", "plugin": "contact/hertz_mindlin"}],
    "stages": [{"name": "s", "components": ["gen", "hertz"], "until": {"steps": 200}}]})";
  const pid_t busy = fork();  // holds a core for the test's length
  if (busy == 0) {
    for (volatile unsigned long i = 0;; ++i) {
    }
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const std::string chosen = run_cli("", dir / "doc.json", dir / "a");
  const std::string left = run_cli("OMP_WAIT_POLICY=active", dir / "doc.json", dir / "b");
  kill(busy, SIGKILL);
  waitpid(busy, nullptr, 0);
  if (sysconf(_SC_NPROCESSORS_ONLN) > 1)
    EXPECT_NE(chosen.find("other process(es) running: "), std::string::npos) << chosen;
  EXPECT_EQ(left.find("other process(es) running"), std::string::npos) << left;
  EXPECT_TRUE(fs::exists(dir / "a" / "results.h5"));
  fs::remove_all(dir);
}
