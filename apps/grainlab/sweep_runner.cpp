// The sweep's process pool: fork/exec of `grainlab run`, wait4, status.json.
#include "sweep_runner.hpp"

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <map>

#include <grainlab/errors.hpp>

#include "sweep_files.hpp"

namespace grainlab::cli {
namespace {

// The running children, for the signal handler (async-signal-safe: a fixed table).
constexpr int kMaxChildren = 256;
volatile pid_t g_children[kMaxChildren] = {};
volatile std::sig_atomic_t g_signal = 0;

void forward(int sig) {
  g_signal = sig;
  for (int i = 0; i < kMaxChildren; ++i)
    if (g_children[i] > 0) ::kill(g_children[i], SIGINT);  // grainlab run checkpoints on SIGINT
}

void track(pid_t pid, bool add) {
  for (int i = 0; i < kMaxChildren; ++i)
    if (add ? g_children[i] == 0 : g_children[i] == pid) {
      g_children[i] = add ? pid : 0;
      return;
    }
}

struct Running {
  pid_t pid = -1;
  const json* entry = nullptr;
  std::string started;
  std::chrono::steady_clock::time_point t0;
};

std::string host_name() {
  char buf[256] = {};
  ::gethostname(buf, sizeof buf - 1);
  return buf;
}

// The last "run failed: ..." or "error: ..." line of the log.
std::string failure_message(const fs::path& log) {
  std::ifstream in(log);
  std::string line, last;
  while (std::getline(in, line))
    if (line.rfind("run failed: ", 0) == 0 || line.rfind("error: ", 0) == 0) last = line;
  return last;
}

Running start(const json& entry, const RunnerOptions& opt) {
  const fs::path folder = opt.dir / entry.at("folder").get<std::string>();
  clear_outputs(folder);
  const std::string log = (folder / "log.txt").string();
  std::vector<std::string> args = {opt.exe.string(), "run", (folder / "experiment.json").string(), "--out",
                                   folder.string(), "--threads", std::to_string(opt.threads), "--quiet"};
  if (!opt.resume.empty() && entry.value("index", 0) >= 0) {
    args.push_back("--resume");
    args.push_back(opt.resume.string());
    for (const auto& p : entry.value("allow_changed", json::array())) {
      args.push_back("--allow-changed");
      args.push_back(p.get<std::string>());
    }
  }
  std::vector<char*> cargs;
  for (auto& a : args) cargs.push_back(a.data());
  cargs.push_back(nullptr);
  int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw RunError(log + ": cannot create: " + std::strerror(errno));
  // Signals blocked from fork to track(): a Ctrl-C in between still reaches this child.
  sigset_t block, old;
  sigemptyset(&block);
  sigaddset(&block, SIGINT);
  sigaddset(&block, SIGTERM);
  sigprocmask(SIG_BLOCK, &block, &old);
  Running r{-1, &entry, utc_now(), std::chrono::steady_clock::now()};
  r.pid = ::fork();
  if (r.pid == 0) {
    ::setpgid(0, 0);  // a terminal's Ctrl-C reaches the sweep only; it forwards once
    ::signal(SIGINT, SIG_DFL);
    ::signal(SIGTERM, SIG_DFL);
    sigprocmask(SIG_SETMASK, &old, nullptr);
    ::dup2(fd, 1);
    ::dup2(fd, 2);
    ::execv(cargs[0], cargs.data());
    std::fprintf(stderr, "error: cannot start %s: %s\n", cargs[0], std::strerror(errno));
    std::fflush(stderr);
    ::_exit(127);
  }
  ::close(fd);
  if (r.pid < 0) {
    sigprocmask(SIG_SETMASK, &old, nullptr);
    throw RunError(std::string("fork failed: ") + std::strerror(errno));
  }
  track(r.pid, true);
  if (g_signal) ::kill(r.pid, SIGINT);
  sigprocmask(SIG_SETMASK, &old, nullptr);
  return r;
}

// status.json of a finished child; returns its exit code (128 + signal when killed).
int finish(const Running& r, int wstatus, const rusage& ru, const RunnerOptions& opt, std::size_t k, std::size_t n) {
  track(r.pid, false);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - r.t0).count();
  const json& e = *r.entry;
  const fs::path folder = opt.dir / e.at("folder").get<std::string>();
  json st = {{"exit_code", WIFEXITED(wstatus) ? WEXITSTATUS(wstatus) : 128 + WTERMSIG(wstatus)},
             {"wall_seconds", wall},
             {"max_rss_bytes", std::int64_t(ru.ru_maxrss) * 1024},  // Linux reports KiB
             {"host", host_name()},
             {"started", r.started},
             {"finished", utc_now()},
             {"doc_hash", e.at("doc_hash")},
             {"message", failure_message(folder / "log.txt")}};
  if (WIFSIGNALED(wstatus)) st["signal"] = WTERMSIG(wstatus);
  if (g_signal) st["interrupted"] = true;
  write_json_atomic(folder / "status.json", st);
  const int code = st["exit_code"];
  char head[64];
  std::snprintf(head, sizeof head, "[%zu/%zu] ", k, n);
  char wall_text[32];
  std::snprintf(wall_text, sizeof wall_text, "%.1f", wall);
  std::string what = code == 0 ? std::string("done in ") + wall_text + " s (exit 0)"
                               : (g_signal ? "interrupted" : "failed") + std::string(" (exit ") +
                                     std::to_string(code) + ")" +
                                     (st["message"] != "" ? ": " + st["message"].get<std::string>() : "");
  if (!opt.quiet || code != 0) std::cout << head << e.at("label").get<std::string>() << ": " << what << std::endl;
  return code;
}

struct SignalScope {
  struct sigaction old_int {}, old_term {};
  SignalScope() {
    struct sigaction sa {};
    sa.sa_handler = forward;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = 0;  // no SA_RESTART: wait4 returns EINTR
    sigaction(SIGINT, &sa, &old_int);
    sigaction(SIGTERM, &sa, &old_term);
  }
  ~SignalScope() {
    sigaction(SIGINT, &old_int, nullptr);
    sigaction(SIGTERM, &old_term, nullptr);
  }
};

}  // namespace

PoolResult run_pool(const json& manifest, const std::vector<std::size_t>& todo, const RunnerOptions& opt) {
  SignalScope scope;
  g_signal = 0;
  const auto& vars = manifest.at("variants");
  const std::size_t n = todo.size();
  std::size_t k = 0, next = 0;
  std::map<pid_t, Running> running;
  PoolResult res;
  while (next < n || !running.empty()) {
    while (!g_signal && next < n && int(running.size()) < std::clamp(opt.jobs, 1, kMaxChildren)) {
      const json& e = vars.at(todo[next++]);
      if (variant_done(opt.dir, e)) {
        if (!opt.quiet) std::cout << "[" << ++k << "/" << n << "] " << e.at("label").get<std::string>() << ": done, skipped" << std::endl;
        continue;
      }
      Running r = start(e, opt);
      running.emplace(r.pid, r);
    }
    if (g_signal && running.empty()) break;
    if (running.empty()) continue;
    int wstatus = 0;
    rusage ru{};
    pid_t pid = ::wait4(-1, &wstatus, 0, &ru);
    if (pid < 0) {
      if (errno == EINTR) continue;
      throw RunError(std::string("wait4 failed: ") + std::strerror(errno));
    }
    auto it = running.find(pid);
    if (it == running.end()) continue;
    if (finish(it->second, wstatus, ru, opt, ++k, n) != 0) ++res.failed;
    running.erase(it);
  }
  res.interrupted = g_signal != 0;
  return res;
}

}  // namespace grainlab::cli
