// Signals a running grainlab gets from people and batch schedulers: SIGTERM (a time limit)
// checkpoints and stops like Ctrl-C, exit 1 with the --resume command; SIGUSR1 in the
// first milliseconds of start-up (before the run can checkpoint) no longer kills it.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

extern char** environ;
namespace fs = std::filesystem;

namespace {

fs::path long_doc(const fs::path& dir) {
  fs::create_directories(dir);
  std::ofstream(dir / "doc.json") << R"({"experiment": "signals",
    "materials": {"sand": {"E": 1e7, "nu": 0.22, "density": 2670, "restitution": 0.5, "mu_s": 0.5}},
    "walls": {"cuboid": {"lo": [0, 0, 0], "hi": [0.01, 0.01, 0.01], "material": "sand"}},
    "dem": {"dt": 2e-6},
    "components": [{"id": "gen", "plugin": "generator/random_loose", "params": {"count": 100, "psd": "uniform_1mm"}},
                   {"id": "hertz", "plugin": "contact/hertz_mindlin"}],
    "stages": [{"name": "s", "components": ["gen", "hertz"], "until": {"steps": 100000000}}]})";
  return dir / "doc.json";
}

pid_t start(const fs::path& doc, const fs::path& out, const fs::path& log) {
  const std::string cmd = std::string("exec " GRAINLAB_BINARY_DIR "/bin/grainlab run ") + doc.string() + " -j1 --out " +
                          out.string() + " > " + log.string() + " 2>&1";  // exec: the pid is grainlab's
  const char* argv[] = {"/bin/sh", "-c", cmd.c_str(), nullptr};
  pid_t pid = 0;
  posix_spawn(&pid, "/bin/sh", nullptr, nullptr, const_cast<char**>(argv), environ);
  return pid;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace

TEST(Signals, SigtermCheckpointsAndStopsLikeCtrlC) {
  const fs::path dir = fs::temp_directory_path() / ("grainlab_sigterm_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const fs::path doc = long_doc(dir), out = dir / "out", log = dir / "log.txt";
  const pid_t sh = start(doc, out, log);
  // wait until the run is stepping (its results file exists and the log says the stage)
  for (int i = 0; i < 200 && slurp(log).find("until 100000000 steps") == std::string::npos; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ASSERT_EQ(kill(sh, SIGTERM), 0);
  int st = 0;
  waitpid(sh, &st, 0);
  const std::string text = slurp(log);
  EXPECT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 1) << text;
  EXPECT_NE(text.find("run failed: interrupted at step "), std::string::npos) << text;
  EXPECT_NE(text.find("continue with --resume "), std::string::npos) << text;
  bool checkpoint = false;
  for (const auto& e : fs::directory_iterator(out))
    checkpoint = checkpoint || e.path().filename().string().rfind("checkpoint_step", 0) == 0;
  EXPECT_TRUE(checkpoint) << text;
  fs::remove_all(dir);
}

// Between main's start and the run's own handler (loading the plugins, validating, building
// the scene) a SIGUSR1 used to kill the process; it is ignored there now. The signals go
// once the process has mapped a plugin library: main has started (the time before main,
// the dynamic loader's, cannot have a handler).
TEST(Signals, EarlySigusr1DoesNotKill) {
  const fs::path dir = fs::temp_directory_path() / ("grainlab_sigusr1_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  std::string text = slurp(long_doc(dir));
  text.replace(text.find("100000000"), 9, "200");
  std::ofstream(dir / "short.json") << text;
  const pid_t pid = start(dir / "short.json", dir / "out", dir / "log.txt");
  bool mapped = false;
  for (int i = 0; i < 2000 && !mapped; ++i) {
    mapped = slurp("/proc/" + std::to_string(pid) + "/maps").find("libgrainlab_") != std::string::npos &&
             slurp("/proc/" + std::to_string(pid) + "/maps").find("plugins/libgrainlab_") != std::string::npos;
    if (!mapped) std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
  int sent = 0;
  while (kill(pid, SIGUSR1) == 0 && sent < 200) {
    ++sent;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    int st = 0;
    if (waitpid(pid, &st, WNOHANG) == pid) {
      EXPECT_TRUE(WIFEXITED(st)) << "killed by signal " << (WIFSIGNALED(st) ? WTERMSIG(st) : 0) << " after " << sent;
      EXPECT_EQ(WIFEXITED(st) ? WEXITSTATUS(st) : -1, 0) << slurp(dir / "log.txt");
      fs::remove_all(dir);
      return;
    }
  }
  int st = 0;
  waitpid(pid, &st, 0);
  EXPECT_TRUE(mapped);
  EXPECT_TRUE(WIFEXITED(st)) << "killed by signal " << (WIFSIGNALED(st) ? WTERMSIG(st) : 0) << " after " << sent;
  fs::remove_all(dir);
}

// Two runs with the same --out used to both exit 0 and leave one mixed results.h5: the
// second is now refused (exit 2) while the first holds the folder, naming its pid; once
// the first has ended (here by SIGTERM) the folder is free again.
TEST(Signals, ASecondRunIntoABusyFolderIsRefused) {
  const fs::path dir = fs::temp_directory_path() / ("grainlab_lock_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const fs::path doc = long_doc(dir), out = dir / "out", log = dir / "log.txt";
  const pid_t first = start(doc, out, log);
  for (int i = 0; i < 200 && slurp(log).find("until 100000000 steps") == std::string::npos; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  const pid_t second = start(doc, out, dir / "log2.txt");
  int st = 0;
  waitpid(second, &st, 0);
  const std::string text = slurp(dir / "log2.txt");
  EXPECT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 2) << text;
  EXPECT_NE(text.find("another grainlab run (pid " + std::to_string(first) + ") is writing into this folder"),
            std::string::npos)
      << text;
  kill(first, SIGTERM);
  waitpid(first, &st, 0);
  std::string short_doc = slurp(doc);
  short_doc.replace(short_doc.find("100000000"), 9, "10");
  std::ofstream(dir / "short.json") << short_doc;
  const pid_t third = start(dir / "short.json", out, dir / "log3.txt");
  waitpid(third, &st, 0);
  EXPECT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 0) << slurp(dir / "log3.txt");
  fs::remove_all(dir);
}
