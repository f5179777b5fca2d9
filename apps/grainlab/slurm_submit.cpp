// Slurm job arrays for sweeps: the script, its submission, and the queue's task states.
#include "slurm_submit.hpp"

#include <sys/wait.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include <grainlab/errors.hpp>

namespace grainlab::cli {
namespace {

std::string quote(const std::string& s) {  // single-quoted for bash
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// stdout (+ stderr) of a shell command and its exit code.
int capture(const std::string& cmd, std::string& out) {
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return -1;
  char buf[4096];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  int st = ::pclose(p);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

}  // namespace

// The #SBATCH lines both job scripts share: name, output file and the resources.
void sbatch_resources(std::ostream& s, const std::string& name, const fs::path& output, const SlurmOptions& opt) {
  s << "#SBATCH --job-name=" << name << "\n"
    << "#SBATCH --output=" << output.string() << "\n"
    << "#SBATCH --cpus-per-task=" << opt.cpus_per_task << "\n";
  if (!opt.time.empty()) s << "#SBATCH --time=" << opt.time << "\n";
  if (!opt.mem.empty()) s << "#SBATCH --mem=" << opt.mem << "\n";
  if (!opt.partition.empty()) s << "#SBATCH --partition=" << opt.partition << "\n";
  for (auto& e : opt.extra) s << "#SBATCH " << e << "\n";
}

SlurmOptions merge_slurm(const json& s, const SlurmOptions& flags) {
  SlurmOptions o;
  if (s.is_object()) {
    o.partition = s.value("partition", "");
    o.time = s.value("time", "");
    o.mem = s.value("mem", "");
    o.cpus_per_task = s.value("cpus_per_task", 0);
    if (s.contains("extra")) o.extra = s["extra"].get<std::vector<std::string>>();
  }
  if (!flags.partition.empty()) o.partition = flags.partition;
  if (!flags.time.empty()) o.time = flags.time;
  if (!flags.mem.empty()) o.mem = flags.mem;
  if (flags.cpus_per_task > 0) o.cpus_per_task = flags.cpus_per_task;
  o.extra.insert(o.extra.end(), flags.extra.begin(), flags.extra.end());
  if (o.cpus_per_task <= 0) o.cpus_per_task = 1;
  return o;
}

fs::path write_sbatch(const fs::path& dir, const std::string& name, const std::vector<std::size_t>& indices,
                      const SlurmOptions& opt, const fs::path& exe) {
  const fs::path sdir = dir / "slurm";
  fs::create_directories(sdir);
  std::string array;
  for (std::size_t i = 0; i < indices.size(); ++i) array += (i ? "," : "") + std::to_string(indices[i]);
  std::ostringstream s;
  s << "#!/bin/bash\n"
    << "# Written by grainlab sweep --slurm: one array task per variant not yet done.\n"
    << "#SBATCH --array=" << array << "\n";
  sbatch_resources(s, name, sdir / "%A_%a.out", opt);
  s << "exec " << quote(exe.string()) << " sweep-task " << quote(dir.string())
    << " \"$SLURM_ARRAY_TASK_ID\" --threads " << opt.cpus_per_task << "\n";
  const fs::path script = sdir / "sweep.sbatch";
  std::ofstream(script) << s.str();
  fs::permissions(script, fs::perms::owner_exec | fs::perms::group_exec, fs::perm_options::add);
  return script;
}

fs::path write_shared_sbatch(const fs::path& dir, const std::string& name, const SlurmOptions& opt, const fs::path& exe) {
  const fs::path sdir = dir / "slurm";
  fs::create_directories(sdir);
  std::ostringstream s;
  s << "#!/bin/bash\n"
    << "# Written by grainlab sweep --slurm: the sweep's shared stages, which every array task resumes from.\n";
  sbatch_resources(s, name, sdir / "%j_shared.out", opt);
  s << "exec " << quote(exe.string()) << " sweep-task " << quote(dir.string()) << " -1 --threads " << opt.cpus_per_task
    << "\n";
  const fs::path script = sdir / "shared.sbatch";
  std::ofstream(script) << s.str();
  fs::permissions(script, fs::perms::owner_exec | fs::perms::group_exec, fs::perm_options::add);
  return script;
}

std::string sbatch_submit(const fs::path& script) {
  std::string out;
  int code = capture("sbatch --parsable " + quote(script.string()) + " 2>&1", out);
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  // the last line is the id (sbatch may warn before it); "id;cluster" on federations
  auto nl = out.rfind('\n');
  std::string id = nl == std::string::npos ? out : out.substr(nl + 1);
  id = id.substr(0, id.find(';'));
  if (code != 0 || id.empty() || id.find_first_not_of("0123456789") != std::string::npos)
    throw RunError("sbatch --parsable " + script.string() + " failed (exit " + std::to_string(code) + "): " + out);
  return id;
}

bool have_squeue() {
  std::string out;
  return capture("command -v squeue 2>/dev/null", out) == 0 && !out.empty();
}

std::map<long, std::string> squeue_tasks(const std::string& job) {
  std::string out;
  std::map<long, std::string> tasks;
  if (capture("squeue -h -j " + quote(job) + " -r -o '%K %T' 2>/dev/null", out) != 0) return tasks;
  std::istringstream in(out);
  std::string id, state;
  while (in >> id >> state) {
    try {
      tasks[std::stol(id)] = state;
    } catch (const std::exception&) {  // "N/A" for a job that is not an array
    }
  }
  return tasks;
}

bool task_active(const std::string& state) {
  for (const char* done : {"COMPLETED", "FAILED", "CANCELLED", "TIMEOUT", "OUT_OF_MEMORY", "NODE_FAIL", "PREEMPTED",
                           "BOOT_FAIL", "DEADLINE", "SPECIAL_EXIT", "REVOKED"})
    if (state.rfind(done, 0) == 0) return false;
  return true;
}

}  // namespace grainlab::cli
