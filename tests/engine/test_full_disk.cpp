// A full disk, a quota or a file size limit while the run writes (docs/reliability.md):
// the run stops with exit 3 and a message naming the file and the cause, everything
// written before the failure reads back, and nothing crashes in HDF5's shutdown. The limit
// is RLIMIT_FSIZE in a child (SIGXFSZ ignored, so writes past it fail with EFBIG): the same
// failed write(2) a full disk gives, reproducible without root or a mount.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "../../framework/src/scheduler/checkpoint.hpp"
#include "../results/h5_read.hpp"
#include "grainlab/errors.hpp"
#include "grainlab/state.hpp"

namespace fs = std::filesystem;

namespace {

const char* kDoc = R"({"experiment": "full_disk",
  "materials": {"sand": {"E": 1e7, "nu": 0.22, "density": 2670, "restitution": 0.5, "mu_s": 0.5}},
  "walls": {"cuboid": {"lo": [0, 0, 0], "hi": [0.012, 0.012, 0.012], "material": "sand"}},
  "gravity": [0, 0, -9.81],
  "dem": {"dt": 2e-6},
  "outputs": {"snapshots_every_steps": 40, "flush_every_steps": 40},
  "components": [{"id": "gen", "plugin": "generator/random_loose", "params": {"count": 400, "psd": "uniform_1mm", "seed": 4}},
                 {"id": "hertz", "plugin": "contact/hertz_mindlin"},
                 {"id": "macro", "plugin": "sink/macro_stress", "every": {"steps": 5}}],
  "stages": [{"name": "fall", "components": ["gen", "hertz", "macro"], "until": {"steps": 20000}}]})";

struct Child {
  int status = 0;
  std::string log;
};

// Runs ARGV with its files limited to `limit` bytes, stdout and stderr into `log`, with
// the environment variable `env` (NAME=VALUE) set when given.
Child run_limited(std::vector<std::string> argv, rlim_t limit, const fs::path& log, const char* env = nullptr) {
  const pid_t pid = fork();
  if (pid == 0) {
    if (env) ::putenv(const_cast<char*>(env));
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(fd, 1);
    ::dup2(fd, 2);
    ::signal(SIGXFSZ, SIG_IGN);  // a write past the limit fails with EFBIG instead of killing
    const rlimit r{limit, limit};
    ::setrlimit(RLIMIT_FSIZE, &r);
    std::vector<char*> a;
    for (auto& s : argv) a.push_back(s.data());
    a.push_back(nullptr);
    ::execv(a[0], a.data());
    ::_exit(127);
  }
  Child c;
  ::waitpid(pid, &c.status, 0);
  std::ifstream in(log);
  c.log.assign(std::istreambuf_iterator<char>(in), {});
  return c;
}

// A run under a 4 MB file size limit: exit 3 with `cause` and the advice in the message,
// and what was written before the failure reads back: every series column whole, every
// snapshot the file lists complete.
void expect_run_stops_and_file_reads(const char* name, const char* env, const char* cause) {
  const fs::path dir = fs::temp_directory_path() / (std::string(name) + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "doc.json") << kDoc;
  const fs::path out = dir / "out";
  const rlim_t kLimit = 4 << 20;  // results.h5 comes near it after some 50 snapshots
  const Child c = run_limited({GRAINLAB_BINARY_DIR "/bin/grainlab", "run", (dir / "doc.json").string(), "-q", "-j1",
                               "--out", out.string()},
                              kLimit, dir / "log.txt", env);
  ASSERT_TRUE(WIFEXITED(c.status)) << "killed by signal " << WTERMSIG(c.status) << ":\n" << c.log;
  EXPECT_EQ(WEXITSTATUS(c.status), 3) << c.log;
  EXPECT_NE(c.log.find("results.h5"), std::string::npos) << c.log;
  EXPECT_NE(c.log.find(cause), std::string::npos) << c.log;
  EXPECT_NE(c.log.find("File too large"), std::string::npos) << c.log;
  EXPECT_NE(c.log.find("Free space"), std::string::npos) << c.log;
  EXPECT_LE(fs::file_size(out / "results.h5"), kLimit);

  rt::File f((out / "results.h5").string());
  const auto steps = rt::read<double>(f.id, "/series/macro/time");
  const auto p = rt::read<double>(f.id, "/series/macro/sigma_1");
  EXPECT_GT(steps.size(), 100u);
  EXPECT_EQ(p.size(), steps.size());
  for (std::size_t k = 1; k < steps.size(); ++k) ASSERT_NEAR(steps[k] - steps[k - 1], 5 * 2e-6, 1e-12) << k;
  // A snapshot is complete when its `contacts` attribute, written last, is there (what
  // the XDMF index and a resume go by); at most the last one may be cut short.
  std::size_t snapshots = 0, cut = 0;
  for (int k = 0; k < 1000; ++k) {
    char snap[32];
    std::snprintf(snap, sizeof snap, "/snapshots/%05d", k);
    if (!rt::exists(f.id, snap)) break;
    double contacts = -1;
    try {
      contacts = rt::attr_double(f.id, snap, "contacts");
    } catch (const std::runtime_error&) {
      ++cut;
      continue;
    }
    EXPECT_EQ(cut, 0u) << snap << " follows a snapshot cut short";
    const auto pos = rt::read<double>(f.id, std::string(snap) + "/position");
    EXPECT_EQ(pos.size(), 3u * 400u) << snap;
    EXPECT_GE(contacts, 0.0);
    ++snapshots;
  }
  EXPECT_LE(cut, 1u);
  EXPECT_GT(snapshots, 3u);
  // the XDMF index lists complete ones only: all of them, or all but the last when the
  // failure came between the snapshot's attributes and its index entry
  std::ifstream xdmf(out / "snapshots.xdmf");
  const std::string text((std::istreambuf_iterator<char>(xdmf)), {});
  std::size_t listed = 0;
  for (std::size_t at = text.find("results.h5:/snapshots/"); at != std::string::npos;
       at = text.find("results.h5:/snapshots/", at + 1))
    listed = std::max(listed, std::size_t(std::stoul(text.substr(at + 22, 5))) + 1);
  EXPECT_LE(listed, snapshots);
  EXPECT_GE(listed + 1, snapshots);
  fs::remove_all(dir);
}

}  // namespace

// The reservation ahead of each write (posix_fallocate) sees the limit first.
TEST(FullDisk, AFailedResultsWriteStopsTheRunAndKeepsWhatWasWritten) {
  expect_run_stops_and_file_reads("grainlab_full_disk", nullptr, "no room to write");
}

// Without the reservation (a file system without fallocate) the write fails inside HDF5:
// the fallback points the file's descriptor at /dev/null so that neither the close nor
// HDF5's shutdown writes the half-done metadata over the last flushed state.
TEST(FullDisk, WithoutTheReservationHdf5sFailedWriteKeepsTheLastFlush) {
  static char env[] = "GRAINLAB_TEST_NO_RESERVATION=1";
  expect_run_stops_and_file_reads("grainlab_full_disk_unreserved", env, "failed");
}

// A checkpoint that cannot be written whole is an error, and the checkpoint of that name
// from before stays as it was (the new one goes to a temporary file first).
TEST(FullDisk, AFailedCheckpointWriteKeepsThePreviousOne) {
  const fs::path dir = fs::temp_directory_path() / ("grainlab_full_ckpt_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string path = (dir / "checkpoint.cbor").string();
  grainlab::SimState s;
  for (int k = 0; k < 20000; ++k) {  // about 3 MB of particles
    s.particles.id.push_back(k);
    for (auto* v : {&s.particles.x, &s.particles.y, &s.particles.z, &s.particles.vx, &s.particles.vy,
                    &s.particles.vz, &s.particles.wx, &s.particles.wy, &s.particles.wz, &s.particles.fx,
                    &s.particles.fy, &s.particles.fz, &s.particles.tx, &s.particles.ty, &s.particles.tz})
      v->push_back(0.1 * k);
    s.particles.radius.push_back(1e-3);
    s.particles.mass.push_back(1e-6);
    s.particles.inertia.push_back(1e-12);
    s.particles.material.push_back(0);
  }
  grainlab::detail::Checkpoint ck;
  ck.state = &s;
  grainlab::detail::write_checkpoint(path, ck);
  const auto size_before = fs::file_size(path);
  const pid_t pid = fork();
  if (pid == 0) {
    ::signal(SIGXFSZ, SIG_IGN);
    const rlimit r{1 << 20, 1 << 20};
    ::setrlimit(RLIMIT_FSIZE, &r);
    try {
      grainlab::detail::write_checkpoint(path, ck);
      ::_exit(10);  // written whole past the limit: cannot be
    } catch (const grainlab::RunError& e) {
      const std::string m = e.what();
      ::_exit(m.find(path) != std::string::npos && m.find("File too large") != std::string::npos ? 0 : 11);
    } catch (...) {
      ::_exit(12);
    }
  }
  int st = 0;
  ::waitpid(pid, &st, 0);
  ASSERT_TRUE(WIFEXITED(st));
  EXPECT_EQ(WEXITSTATUS(st), 0) << "10: no error; 11: the message lacks the file or the cause; 12: another error";
  EXPECT_EQ(fs::file_size(path), size_before);
  EXPECT_NO_THROW(grainlab::detail::read_checkpoint(path));
  EXPECT_FALSE(fs::exists(path + ".tmp"));
  fs::remove_all(dir);
}
