// `grainlab sweep`: expand, write the folder, then run locally (a process pool) or submit a
// Slurm job array; `--status` reads the folder back. `sweep-task` runs one variant (an array
// task) with the same runner as the pool.
#include "sweep_command.hpp"

#include <unistd.h>

#include <boost/dll/runtime_symbol_info.hpp>
#include <iostream>
#include <thread>

#include <grainlab/errors.hpp>
#include <grainlab/experiment.hpp>
#include <grainlab/sweep.hpp>

#include "sweep_files.hpp"
#include "sweep_runner.hpp"
#include "sweep_summary.hpp"

namespace grainlab::cli {
namespace {

fs::path this_executable() {
  boost::system::error_code ec;
  auto exe = boost::dll::program_location(ec);
  if (ec) throw RunError("cannot find the grainlab executable's path: " + ec.message());
  return fs::absolute(exe.string());
}

fs::path output_dir(const SweepArgs& a, const std::string& name) {
  return fs::absolute(a.out.empty() ? fs::path("out") / sanitize_label(name) : fs::path(a.out));
}

std::vector<std::size_t> not_done(const fs::path& dir, const json& manifest) {
  std::vector<std::size_t> out;
  for (const auto& v : manifest.at("variants"))
    if (!variant_done(dir, v)) out.push_back(v.at("index"));
  return out;
}

std::map<long, std::string> queue_states(const json& manifest) {
  const json& jobs = manifest.value("slurm_jobs", json::array());
  if (jobs.empty() || !have_squeue()) return {};
  return squeue_tasks(jobs.back().get<std::string>());
}

// The sweep's shared stages (docs/sweeps.md): run once, before the variants, which resume
// from their checkpoint. Returns the checkpoint ("" without shared stages).
fs::path shared_checkpoint(const fs::path& dir, const json& manifest) {
  return manifest.contains("shared") ? dir / manifest["shared"].at("checkpoint").get<std::string>() : fs::path();
}
PoolResult run_shared(const json& manifest, const RunnerOptions& opt) {
  const json one = {{"variants", json::array({manifest.at("shared")})}};
  return run_pool(one, {0}, opt);
}

int report(const fs::path& dir, const json& manifest, bool write) {
  const json rows = summary_rows(dir, manifest, queue_states(manifest));
  std::cout << "\n";
  print_summary(rows);
  if (write) write_summary(dir, manifest, rows);
  return summary_exit_code(rows);
}

int status(const SweepArgs& a, const Registry& reg) {
  fs::path dir = fs::is_directory(a.file) ? fs::absolute(a.file) : fs::path();
  if (dir.empty()) {
    json doc = load_document(a.file);
    if (!doc.contains("sweep")) throw InputError(a.file + ": /sweep: no sweep block and not a sweep output folder");
    dir = a.out.empty() ? output_dir(a, resolve_sweep(a.file, a.sets, reg).name) : fs::absolute(a.out);
  }
  const json manifest = read_manifest(dir);
  std::cout << "sweep " << manifest.value("name", "") << ": " << manifest["variants"].size() << " variants in "
            << dir.string() << "\n";
  return report(dir, manifest, false);
}

int submit(const SweepArgs& a, const Sweep& sw, const fs::path& dir, json manifest) {
  const std::vector<std::size_t> todo = not_done(dir, manifest);
  if (todo.empty()) {
    std::cout << "all " << manifest["variants"].size() << " variants are done; nothing to submit\n";
    return report(dir, manifest, true);
  }
  // stale statuses go now, so --status shows these as pending until their tasks start
  for (std::size_t i : todo) clear_outputs(dir / manifest["variants"][i]["folder"].get<std::string>());
  SlurmOptions opt = merge_slurm(sw.options.value("slurm", json::object()), a.slurm_flags);
  if (manifest.contains("shared") && !variant_done(dir, manifest["shared"])) {
    // the shared stages as one job; the array starts when it has succeeded
    clear_outputs(dir / "shared");
    const fs::path shared = write_shared_sbatch(dir, sanitize_label(sw.name) + "_shared", opt, this_executable());
    const std::string first = sbatch_submit(shared);
    manifest["slurm_jobs"].push_back(first);
    std::cout << "submitted Slurm job " << first << " (the shared stages; " << shared.string() << ")" << std::endl;
    opt.extra.push_back("--dependency=afterok:" + first);
  }
  const fs::path script = write_sbatch(dir, sanitize_label(sw.name), todo, opt, this_executable());
  const std::string job = sbatch_submit(script);
  manifest["slurm_jobs"].push_back(job);
  write_json_atomic(dir / "sweep.json", manifest);
  std::cout << "submitted Slurm job " << job << " (" << todo.size() << " array tasks; " << script.string() << ")"
            << std::endl;
  if (!a.wait) {
    std::cout << "follow it with: grainlab sweep " << dir.string() << " --status\n";
    return 0;
  }
  if (!have_squeue()) throw RunError("--wait needs squeue on the PATH");
  for (;;) {
    bool active = false;
    for (auto& [task, state] : squeue_tasks(job)) active = active || task_active(state);
    if (!active) break;
    ::sleep(2);
  }
  return report(dir, manifest, true);
}

}  // namespace

void add_sweep_commands(CLI::App& app, SweepArgs& a) {
  auto* s = app.add_subcommand("sweep", "expand a document's sweep block and run every variant (local pool or Slurm "
                                        "job array); see docs/sweeps.md");
  s->add_option("file", a.file, "experiment document with a sweep block (or, with --status, a sweep output folder)")
      ->required();
  s->add_option("--out,-o", a.out, "sweep output folder (default: out/<sweep name>)");
  s->add_option("--jobs,-J", a.jobs, "variants run at once (default: sweep.jobs, else cores / threads)")
      ->check(CLI::PositiveNumber);
  s->add_option("--threads,-j", a.threads, "OpenMP threads per variant (default: sweep.threads, else 1)")
      ->check(CLI::NonNegativeNumber);
  s->add_option("--set,-s", a.sets, "override a value of the base document: /json/pointer=value (repeatable)");
  s->add_flag("--dry-run", a.dry_run, "write the manifest and variant documents, print the variants, run nothing");
  s->add_flag("--quiet,-q", a.quiet, "only failures and the summary");
  auto* slurm = s->add_flag("--slurm", a.slurm, "submit a Slurm job array (sbatch) instead of running here");
  s->add_option("--partition", a.slurm_flags.partition, "sbatch --partition (over sweep.slurm)")->needs(slurm);
  s->add_option("--time", a.slurm_flags.time, "sbatch --time, e.g. 00:30:00")->needs(slurm);
  s->add_option("--cpus-per-task", a.slurm_flags.cpus_per_task, "sbatch --cpus-per-task; the variant's threads")
      ->needs(slurm)
      ->check(CLI::PositiveNumber);
  s->add_option("--mem", a.slurm_flags.mem, "sbatch --mem, e.g. 2G")->needs(slurm);
  s->add_option("--sbatch-arg", a.slurm_flags.extra, "one more #SBATCH argument, written as --sbatch-arg=--account=x (repeatable)")
      ->needs(slurm);
  s->add_flag("--wait", a.wait, "with --slurm: poll squeue every 2 s until the job has left the queue, then summarize")
      ->needs(slurm);
  s->add_flag("--status", a.status, "print the summary of an existing sweep folder (exit 0 done, 3 pending, 1 failed)")
      ->excludes(slurm);
  a.sweep = s;

  auto* t = app.add_subcommand("sweep-task", "run one variant of a written sweep folder (a Slurm array task)");
  t->group("");  // internal: the job script calls it
  t->add_option("dir", a.task_dir, "sweep output folder")->required();
  t->add_option("index", a.task_index, "variant index")->required();
  t->add_option("--threads,-j", a.threads, "OpenMP threads")->check(CLI::NonNegativeNumber);
  a.task = t;
}

int run_sweep_command(const SweepArgs& a, const Registry& reg) {
  if (a.status) return status(a, reg);
  const Sweep sw = resolve_sweep(a.file, a.sets, reg);
  const fs::path dir = output_dir(a, sw.name);
  json manifest = write_sweep_folder(dir, sw, a.file);
  std::cout << "sweep " << sw.name << ": " << sw.variants.size() << " variants in " << dir.string()
            << (sw.reference_label.empty() ? "" : "; reference " + sw.reference_label) << std::endl;
  if (a.dry_run) {
    for (const auto& v : sw.variants)
      std::cout << "  " << v.folder << (variant_done(dir, manifest["variants"][v.index]) ? "  (done)" : "") << "\n";
    return 0;
  }
  if (a.slurm) return submit(a, sw, dir, manifest);
  RunnerOptions opt;
  opt.exe = this_executable();
  opt.dir = dir;
  opt.threads = a.threads >= 0 ? a.threads : sw.options.value("threads", 1);
  const int cores = std::max(1u, std::thread::hardware_concurrency());
  opt.jobs = a.jobs > 0 ? a.jobs : sw.options.value("jobs", std::max(1, cores / std::max(1, opt.threads)));
  opt.quiet = a.quiet;
  if (manifest.contains("shared")) {
    const PoolResult sh = run_shared(manifest, opt);
    if (sh.interrupted || sh.failed > 0) {
      std::cout << "the shared stages failed (" << (dir / "shared" / "log.txt").string()
                << "); no variant ran\n";
      return 1;
    }
    opt.resume = shared_checkpoint(dir, manifest);
  }
  std::vector<std::size_t> all;
  for (const auto& v : sw.variants) all.push_back(v.index);
  const PoolResult res = run_pool(manifest, all, opt);
  const int code = report(dir, manifest, true);
  if (res.interrupted) {
    std::cout << "interrupted; rerun the same command to finish the sweep\n";
    return 1;
  }
  return res.failed > 0 ? 1 : code;
}

int run_sweep_task(const SweepArgs& a) {
  const fs::path dir = fs::absolute(a.task_dir);
  const json manifest = read_manifest(dir);
  const auto& vars = manifest.at("variants");
  RunnerOptions so;
  so.exe = this_executable();
  so.dir = dir;
  so.threads = a.threads >= 0 ? a.threads : 1;
  if (a.task_index == -1 && manifest.contains("shared")) {  // the shared stages' job
    const PoolResult res = run_shared(manifest, so);
    return res.failed > 0 || res.interrupted ? 1 : 0;
  }
  if (a.task_index < 0 || std::size_t(a.task_index) >= vars.size())
    throw InputError(dir.string() + "/sweep.json: no variant " + std::to_string(a.task_index) + " (" +
                     std::to_string(vars.size()) + " variants)");
  RunnerOptions opt;
  opt.exe = this_executable();
  opt.dir = dir;
  opt.threads = a.threads >= 0 ? a.threads : 1;
  opt.jobs = 1;
  opt.resume = shared_checkpoint(dir, manifest);
  const PoolResult res = run_pool(manifest, {std::size_t(a.task_index)}, opt);
  return res.failed > 0 || res.interrupted ? 1 : 0;
}

}  // namespace grainlab::cli
