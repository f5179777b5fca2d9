// A run killed with SIGKILL leaves a results.h5 that opens with default properties (as h5py
// would) and holds everything written before its last flush, exactly.
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include "grainlab/hdf5_recorder.hpp"
#include "h5_read.hpp"
#include "snapshot_scene.hpp"

namespace {

constexpr int kFlushedRows = 1000;  // 3 full 256-row blocks + 232 rows written by flush()
constexpr int kLostRows = 20;       // buffered after the flush: lost by design

double value(int k) { return 0.25 * k - 3.0; }

// The child: write, flush, buffer some more, tell the parent, wait to be killed.
[[noreturn]] void child(const std::string& dir, int ready_fd) {
  try {
    grainlab::Hdf5Recorder rec(dir);
    rec.write_metadata({{"experiment", "killed"}}, grainlab::json::array());
    for (int k = 0; k < kFlushedRows; ++k) rec.row("macro", {{"time", value(k)}, {"q", -value(k)}});
    std::vector<double> h(18 * 36, 0.75);
    rec.array("/histograms/initial/normals", h, {18, 36});
    rt::SnapScene sc;
    rec.snapshot(sc.s, "before_kill");
    rec.flush();
    for (int k = kFlushedRows; k < kFlushedRows + kLostRows; ++k)
      rec.row("macro", {{"time", value(k)}, {"q", -value(k)}});
    char c = 'r';
    if (write(ready_fd, &c, 1) != 1) _exit(3);
    for (;;) pause();
  } catch (...) {
    _exit(2);
  }
}

}  // namespace

TEST(Hdf5Durability, KilledRunKeepsEverythingBeforeLastFlush) {
  rt::TempDir dir("kill");
  int fds[2];
  ASSERT_EQ(pipe(fds), 0);
  pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    close(fds[0]);
    child(dir.str(), fds[1]);
  }
  close(fds[1]);
  pollfd p{fds[0], POLLIN, 0};
  const int ready = poll(&p, 1, 20000);  // the child needs well under a second
  char c = 0;
  const bool got = ready == 1 && read(fds[0], &c, 1) == 1;
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  close(fds[0]);
  ASSERT_TRUE(got) << "child did not reach the kill point (exit status " << status << ")";
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);

  rt::File f(dir.h5());  // throws if the killed file does not open
  auto t = rt::read<double>(f.id, "/series/macro/time");
  auto q = rt::read<double>(f.id, "/series/macro/q");
  ASSERT_EQ(t.size(), std::size_t(kFlushedRows));
  ASSERT_EQ(q.size(), std::size_t(kFlushedRows));
  for (int k = 0; k < kFlushedRows; ++k) {
    ASSERT_EQ(t[k], value(k)) << k;
    ASSERT_EQ(q[k], -value(k)) << k;
  }
  EXPECT_EQ(rt::read<double>(f.id, "/histograms/initial/normals"), std::vector<double>(18 * 36, 0.75));
  EXPECT_EQ(rt::attr_string(f.id, "/snapshots/00000", "label"), "before_kill");
  EXPECT_EQ(rt::read<double>(f.id, "/snapshots/00000/contacts/fn"), (std::vector<double>{8, 16}));
  EXPECT_NE(rt::attr_string(f.id, "/meta", "config_json").find("killed"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(dir.path / "snapshots.xdmf"));
}
