// grainlab advise: probes every stage (set up, judged, no step) and reads its time scales
// against the limits the stability map measured (docs/speed-accuracy.md). The numbers in
// the rules below are measured there, on the small undrained scene; each line says so.
#include "advise_command.hpp"

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>

#include <grainlab/errors.hpp>
#include <grainlab/experiment.hpp>
#include <grainlab/scheduler.hpp>

namespace grainlab::cli {
namespace {

namespace fs = std::filesystem;

// PISO's default acoustic Courant limit (max_acoustic_courant), from the stability map
// (docs/speed-accuracy.md: u within 1 % of the Darcy solver up to 3, 3x off at 4).
constexpr double kPisoDefault = 2.0;

std::string num(double v) {
  std::ostringstream o;
  o << std::setprecision(3) << v;
  return o.str();
}

struct Scales {
  std::map<std::string, double> v;
  bool has(const std::string& k) const { return v.count(k) && v.at(k) > 0 && std::isfinite(v.at(k)); }
  double operator[](const std::string& k) const { return has(k) ? v.at(k) : 0.0; }
  // How many times faster the pore pressure evens out (sound or diffusion across the
  // sample, the slower) than the loading strains the sample by 1 %; 0 when unknown.
  double equalisation_ratio() const {
    const double load = (*this)["servo.time_to_1pct_strain"];
    const double t_eq = std::max((*this)["fluid.acoustic_sample"], (*this)["fluid.pore_pressure_diffusion"]);
    return has("fluid.acoustic_sample") && load > 0 && t_eq > 0 ? load / t_eq : 0.0;
  }
};

// The scene-wide lines no single component owns (the components' own verdicts, e.g. the
// contact model's on dt and a field fluid's on its coupling, come with the probe).
std::vector<std::string> advice(const StageProbe& p, const Scales& t) {
  std::vector<std::string> out;
  if (const double ratio = t.equalisation_ratio(); ratio > 0) {
    out.push_back("fluid: the pore pressure evens out " + num(ratio) + " x faster than the loading strains the sample by "
                  "1 %: " + (ratio > 100 ? std::string("a uniform pressure (fluid/lumped_undrained) is enough for u")
                                         : std::string("a field solver is needed (piso or cvode)")));
  }
  if (p.particles > 0 && p.particles < 5000)
    out.push_back(std::to_string(p.particles) + " grains: the early response is the material's (u peak within 8 % of "
                  "18,000 grains), but past 1 % strain samples differ by up to 2x in q (docs/validation-undrained.md)");
  return out;
}

// The cheapest set the rules above support, for the stage that has a fluid and a loading.
std::string cheapest(const Scales& t) {
  const double ratio = t.equalisation_ratio(), dt = t["dem.time_step"];
  if (!(ratio > 0) || !t.has("dem.time_step")) return "";
  std::ostringstream o;
  o << "dt_fraction 0.2 (of the Rayleigh step); ";
  if (ratio > 100)
    o << "fluid/lumped_undrained (u uniform: " << num(ratio)
      << " x); a field solver adds the grains' drag and pressure gradients: on the small default the field solvers' q "
         "was 4-8 % from the lumped fluid's up to 5 % strain (docs/fluid-models.md)";
  else if (t.has("fluid.acoustic_cell") && kPisoDefault * t["fluid.acoustic_cell"] >= dt)
    o << "fluid/piso_compressible coupled every " << num(std::floor(kPisoDefault * t["fluid.acoustic_cell"] / dt))
      << " steps at this mesh";
  else
    o << "fluid/cvode_compressible (sound crosses a cell faster than a DEM step)";
  return o.str();
}

}  // namespace

void add_advise_command(CLI::App& app, AdviseArgs& a) {
  a.command = app.add_subcommand(
      "advise", "the scene's time scales per stage, the guards a run would trip and the cheapest model set");
  a.command->add_option("file", a.file, "experiment document (.json or .xml)")->required();
  a.command->add_option("--set,-s", a.sets, "override a value: /json/pointer=value (repeatable)");
  a.command->add_option("--resume", a.resume,
                        "judge from this checkpoint's state (e.g. the consolidation's) instead of the generated packing");
}

int run_advise_command(const AdviseArgs& a, const Registry& reg) {
  json doc = resolve_experiment(a.file, a.sets, reg);
  const fs::path tmp = fs::temp_directory_path() / ("grainlab_advise_" + std::to_string(::getpid()));
  RunOptions opt;
  opt.out_dir = tmp.string();
  opt.quiet = true;
  opt.resume = a.resume;
  opt.probe_only = true;
  // A probe asks "what if": judging a changed document on a checkpoint's state (another dt
  // or model from the consolidated packing) is its purpose, so changes are accepted, with
  // a warning naming each.
  opt.allow_changes = true;
  std::vector<StageProbe> probes;
  opt.on_probe = [&](const StageProbe& p) { probes.push_back(p); };
  try {
    run_experiment(doc, reg, opt);
  } catch (...) {
    fs::remove_all(tmp);
    throw;
  }
  fs::remove_all(tmp);

  std::cout << a.file << ": "
            << (a.resume.empty() ? "judged on the generated packing (later stages: pass --resume <checkpoint> for "
                                   "their real start state)"
                                 : "judged from " + a.resume)
            << "\n";
  bool unstable = false;
  std::string best;
  for (const auto& p : probes) {
    std::cout << "\nstage '" << p.stage << "' (" << p.particles << " particles)\n";
    if (!p.not_judged.empty()) {
      std::cout << "  not judged: " << p.not_judged << "\n  (judge it from the previous stage's checkpoint: "
                << "grainlab advise FILE --resume <out>/checkpoint_<k>_<stage>.cbor)\n";
      continue;
    }
    Scales t;
    for (const auto& s : p.scales) {
      t.v[s.name] = s.seconds;
      std::cout << "  " << std::left << std::setw(34) << s.name << std::setw(11) << num(s.seconds) << " s  " << s.what
                << "\n";
    }
    for (const auto& u : p.unstable) std::cout << "  UNSTABLE: " << u << "\n", unstable = true;
    for (const auto& v : p.verdicts) std::cout << "  " << (v.find(": advice: ") != std::string::npos ? "" : "warning: ") << v << "\n";
    for (const auto& l : advice(p, t)) std::cout << "  advice: " << l << "\n";
    if (const auto c = cheapest(t); !c.empty()) best = "stage '" + p.stage + "': " + c;
  }
  if (!best.empty()) std::cout << "\ncheapest model set: " << best << "\n";
  return unstable ? 1 : 0;
}

}  // namespace grainlab::cli
