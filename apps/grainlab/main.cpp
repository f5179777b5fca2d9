// grainlab: the command line. Exit codes: 0 success, 2 bad input (InputError, PluginError,
// bad arguments), 1 run failure (RunError or anything else), 3 results or a checkpoint
// could not be written (OutputError: disk full, quota, file size limit). See docs/cli.md.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <boost/dll/runtime_symbol_info.hpp>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>

#include <grainlab/errors.hpp>
#include <grainlab/experiment.hpp>
#include <grainlab/registry.hpp>
#include <grainlab/scheduler.hpp>
#include <grainlab/simd.hpp>
#include <grainlab/sweep.hpp>
#include <grainlab/version.hpp>

#include "listing.hpp"
#include "advise_command.hpp"
#include "busy_machine.hpp"
#include "sweep_command.hpp"

namespace fs = std::filesystem;
using namespace grainlab;

namespace {

void write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw InputError(path + ": cannot write the file");
  out << text;
  if (!out) throw InputError(path + ": writing failed");
}

bool ends_with(const std::string& s, const std::string& t) {
  return s.size() >= t.size() && s.compare(s.size() - t.size(), t.size(), t) == 0;
}

// A plotting script (grainlab_plot.py, grainlab_compare.py): next to an installed grainlab
// first, else in the source tree.
std::string plot_script(const std::string& name) {
  std::vector<fs::path> candidates;
  boost::system::error_code ec;
  auto exe = boost::dll::program_location(ec);
  if (!ec) candidates.push_back(fs::path(exe.string()).parent_path().parent_path() / "share/grainlab/plot" / name);
  candidates.push_back(fs::path(GRAINLAB_SOURCE_DIR) / "apps/plot" / name);
  for (auto& c : candidates)
    if (fs::exists(c)) return c.string();
  std::string tried;
  for (auto& c : candidates) tried += "\n  " + c.string();
  throw RunError(name + " not found; looked in:" + tried);
}

// Replaces this process by /usr/bin/python3 SCRIPT ARGS... (returns only on failure).
[[noreturn]] void exec_python(const std::string& script, const std::vector<std::string>& script_args) {
  std::vector<std::string> args = {"/usr/bin/python3", script};
  args.insert(args.end(), script_args.begin(), script_args.end());
  std::vector<char*> cargs;
  for (auto& a : args) cargs.push_back(a.data());
  cargs.push_back(nullptr);
  std::cout.flush();
  execv(cargs[0], cargs.data());
  throw RunError(std::string("cannot start /usr/bin/python3: ") + std::strerror(errno));
}

}  // namespace

int main(int argc, char** argv) {
  // A checkpoint request (kill -USR1) before the run's stepping has started has nothing to
  // save: ignored, where its default action would kill the process (exit 138).
  std::signal(SIGUSR1, SIG_IGN);
  cli::wait_passively_if_busy(argc, argv);  // before OpenMP starts its threads
  CLI::App app{"grainlab: CFD-DEM virtual laboratory tests on granular soils", "grainlab"};
  app.set_version_flag("--version", std::string("grainlab ") + kVersion + " (git " + git_revision() +
                                        ", plugin ABI " + std::to_string(kAbiVersion) +
                                        ", vectors " + simd_name(simd_level_supported()) + ")");
  app.require_subcommand(1);

  std::string file, out_dir = "out", resume, in_path, out_path;
  std::vector<std::string> sets, plot_files, compare_results;
  std::string reference, labels;
  int threads = 0;
  bool quiet = false, as_json = false, as_markdown = false, print = false;

  auto* run = app.add_subcommand("run", "run an experiment (JSON or XML), writing results into --out");
  run->add_option("file", file, "experiment document (.json or .xml)")->required();
  run->add_option("--out,-o", out_dir, "output directory (results.h5, checkpoints, log)")->capture_default_str();
  run->add_option("--set,-s", sets, "override a value: /json/pointer=value (repeatable)");
  run->add_option("--threads,-j", threads, "OpenMP threads at most (0: OpenMP's default)")->check(CLI::NonNegativeNumber);
  bool fixed_threads = false;
  run->add_flag("--fixed-threads", fixed_threads,
                "keep the thread count while other processes hold cores (default: fewer threads then, "
                "the results do not depend on it)");
  run->add_option("--resume", resume, "checkpoint file to resume from");
  std::vector<std::string> allow_changed;
  bool allow_changes = false;
  run->add_option("--allow-changed", allow_changed,
                  "with --resume: accept a deliberate change of the physics at or below this JSON pointer "
                  "(repeatable), e.g. /dem/dt or /components/2")
      ->allow_extra_args(false);
  run->add_flag("--allow-changes", allow_changes,
                "with --resume: accept any change of the physics from the checkpoint's experiment");
  std::vector<std::int64_t> checkpoint_at;
  run->add_option("--checkpoint-at", checkpoint_at,
                  "write a mid-stage checkpoint at these run steps (also: kill -USR1 <pid>)");
  run->add_flag("--quiet,-q", quiet, "no progress output");

  auto* validate = app.add_subcommand("validate", "check an experiment against the schema and the plugins");
  validate->add_option("file", file, "experiment document (.json or .xml)")->required();
  validate->add_option("--set,-s", sets, "override a value: /json/pointer=value (repeatable)");
  validate->add_flag("--print", print, "print the resolved document (defaults filled) as JSON");

  cli::SweepArgs sweep_args;
  cli::add_sweep_commands(app, sweep_args);
  cli::AdviseArgs advise_args;
  cli::add_advise_command(app, advise_args);

  auto* plugins = app.add_subcommand("plugins", "list the plugins found and their parameters");
  auto* j = plugins->add_flag("--json", as_json, "JSON array, one object per plugin");
  plugins->add_flag("--markdown", as_markdown, "Markdown (docs/plugins.md)")->excludes(j);

  auto* schema_cmd = app.add_subcommand("schema", "print the experiment JSON schema (core layout + plugin params)");

  auto* convert = app.add_subcommand("convert", "convert between the JSON and XML syntaxes (by extension)");
  convert->add_option("in", in_path, "input .json or .xml")->required();
  convert->add_option("out", out_path, "output .json or .xml")->required();

  auto* plot = app.add_subcommand("plot", "make PNG plots from results.h5 files");
  plot->add_option("files", plot_files, "results.h5 files")->required();
  plot->add_option("--out,-o", out_dir, "directory for the PNG files")->required();

  auto* compare = app.add_subcommand("compare", "compare runs: curves, cost, error against a reference, Pareto chart");
  compare->add_option("results", compare_results, "results.h5 files, run folders or sweep folders")->required();
  compare->add_option("--out,-o", out_dir, "directory for index.html, its PNGs and compare.json")->required();
  compare->add_option("--reference", reference, "reference variant: a results.h5 or folder path, or a label");
  compare->add_option("--labels", labels, "one label per variant, comma-separated");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int code = app.exit(e);  // prints help, version or the usage error
    return code == 0 ? 0 : 2;
  }

  try {
    if (*run) {
      const Registry& reg = default_registry();
      if (load_document(file).contains("sweep"))
        throw InputError(file + ": /sweep: this document declares a sweep; run its variants with `grainlab sweep " +
                         file + "`, or remove /sweep to run the base document");
      json doc = resolve_experiment(file, sets, reg);
      RunOptions opt;
      opt.out_dir = out_dir;
      opt.threads = threads;
      opt.adapt_threads = !fixed_threads;
      opt.resume = resume;
      opt.allow_changed = allow_changed;
      opt.allow_changes = allow_changes;
      if ((!allow_changed.empty() || allow_changes) && resume.empty())
        throw InputError("--allow-changed and --allow-changes go with --resume CHECKPOINT: a fresh run has "
                         "nothing to compare with");
      opt.checkpoint_at_steps = checkpoint_at;
      opt.quiet = quiet;
      try {
        run_experiment(doc, reg, opt);
      } catch (InputError& e) {  // found while running (an unpublished metric): name the file too
        for (auto& m : e.messages)
          if (m.rfind("/", 0) == 0) m = file + ": " + m;
        throw;
      }
    } else if (*advise_args.command) {
      return cli::run_advise_command(advise_args, default_registry());
    } else if (*sweep_args.sweep) {
      return cli::run_sweep_command(sweep_args, default_registry());
    } else if (*sweep_args.task) {
      return cli::run_sweep_task(sweep_args);
    } else if (*validate && load_document(file).contains("sweep")) {
      Sweep sw = resolve_sweep(file, sets, default_registry());
      std::string labels;
      for (auto& v : sw.variants) labels += (labels.empty() ? "" : "; ") + v.label;
      std::cout << file << ": valid sweep (" << sw.variants.size() << " variants: " << labels << ")\n";
    } else if (*validate) {
      json doc = resolve_experiment(file, sets, default_registry());
      if (print) std::cout << to_json_text(doc);
      else
        std::cout << file << ": valid (" << doc["components"].size() << " components, " << doc["stages"].size()
                  << " stages)\n";
    } else if (*plugins) {
      const Registry& reg = default_registry();
      if (as_json) std::cout << cli::plugins_json(reg).dump(2) << "\n";
      else if (as_markdown) std::cout << cli::plugins_markdown(reg);
      else std::cout << cli::plugins_text(reg);
    } else if (*schema_cmd) {
      std::cout << experiment_schema(default_registry()).dump(2) << "\n";
    } else if (*convert) {
      json doc = load_document(in_path);
      if (ends_with(out_path, ".xml")) write_text(out_path, json_to_xml(doc));
      else if (ends_with(out_path, ".json")) write_text(out_path, to_json_text(doc));
      else throw InputError(out_path + ": unknown output type; use a .json or .xml file name");
    } else if (*plot) {
      std::vector<std::string> args = plot_files;
      args.insert(args.end(), {"--out", out_dir});
      exec_python(plot_script("grainlab_plot.py"), args);
    } else if (*compare) {
      std::vector<std::string> args = compare_results;
      args.insert(args.end(), {"--out", out_dir});
      if (!reference.empty()) args.insert(args.end(), {"--reference", reference});
      if (!labels.empty()) args.insert(args.end(), {"--labels", labels});
      exec_python(plot_script("grainlab_compare.py"), args);
    }
    return 0;
  } catch (const InputError& e) {
    for (auto& m : e.messages) std::cerr << "error: " << m << "\n";
    return 2;
  } catch (const PluginError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const OutputError& e) {  // disk full, quota, file size limit: exit 3
    std::cerr << "run failed: " << e.what() << "\n";
    // A results file whose write failed inside HDF5 stays in HDF5's tables (its descriptor
    // on /dev/null): HDF5's shutdown at exit would crash closing it (SIGSEGV in
    // H5F__close_cb, FullDisk.WithoutTheReservationHdf5sFailedWriteKeepsTheLastFlush).
    // Everything of ours is closed by now: leave without the exit handlers.
    std::fflush(nullptr);
    std::_Exit(3);
  } catch (const RunError& e) {
    std::cerr << "run failed: " << e.what() << "\n";
    return 1;
  } catch (const std::bad_alloc&) {
    std::cerr << "run failed: out of memory (the scene, its contacts or a solver's matrices did not fit; fewer "
                 "particles or cells, or a machine with more memory)\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "run failed: " << e.what() << "\n";
    return 1;
  }
}
