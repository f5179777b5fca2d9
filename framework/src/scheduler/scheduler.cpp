// The scheduler: builds the scene and the components from a resolved graph, then runs the
// stages in order, each step through a Stepper (grainlab/stepper.hpp: the one step order)
// with the stage's components placed in its phases: fluids couple in pre_force at their
// intervals; servos, components' own end_of_step hooks, the core metrics and the sinks
// run in end_of_step.
#include "grainlab/scheduler.hpp"

#include <omp.h>
#include <sys/resource.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <set>
#include <iomanip>
#include <sstream>

#include "checkpoint.hpp"
#include "end_condition.hpp"
#include "folder_lock.hpp"
#include "grainlab/dem_engine.hpp"
#include "grainlab/errors.hpp"
#include "grainlab/hdf5_recorder.hpp"
#include "grainlab/registry.hpp"
#include "grainlab/stepper.hpp"
#include "progress.hpp"
#include "resume_check.hpp"
#include "scene.hpp"
#include "thread_governor.hpp"

namespace grainlab {
namespace {

// Steps a stage's metrics have to appear before an end condition on a missing one is an
// input error: sink/macro_stress publishes every metrics_every steps (100 by default, at
// most this many).
constexpr std::int64_t kMetricGrace = 10000;

std::atomic<bool> g_interrupted{false};
std::atomic<bool> g_checkpoint_requested{false};
extern "C" void on_sigint(int) { g_interrupted = true; }
extern "C" void on_sigusr1(int) { g_checkpoint_requested = true; }

// When a component is due: every N steps, every T seconds, or every delta of a metric.
struct Interval {
  enum Kind { Steps, Time, Metric, None } kind = None;
  double every = 0;
  std::string metric;
  double last = -std::numeric_limits<double>::infinity();

  static Interval from(const json& node) {
    Interval i;
    if (!node.contains("every")) return i;
    const json& e = node.at("every");
    if (e.contains("steps")) { i.kind = Steps; i.every = e.at("steps").get<double>(); }
    else if (e.contains("time")) { i.kind = Time; i.every = e.at("time").get<double>(); }
    else if (e.contains("metric")) {
      i.kind = Metric; i.metric = e.at("metric").get<std::string>();
      i.every = e.at("delta").get<double>();
    }
    return i;
  }
  double value(const SimState& s) const {
    switch (kind) {
      case Steps: return double(s.step);
      case Time: return s.time;
      case Metric: return s.metric(metric);
      default: return 0;
    }
  }
  bool due(const SimState& s) const {
    if (kind == None) return false;
    return std::abs(value(s) - last) >= every * (1 - 1e-9);
  }
  void mark(const SimState& s) { last = value(s); }
};

struct Instance {
  std::string id, plugin, category, pointer;
  json node;
  std::unique_ptr<Component> obj;
  Interval interval;                            // its `every`: a sink's records, a fluid's couplings
  std::array<Interval, kPhases> phase_interval;  // the same `every`, for its at_phase hooks
  double coupled_at = 0;                        // a fluid's last coupling time (s)
  double coupling_seconds = 0;                  // a fluid's wall time inside couple() so far
  bool every_step() const { return interval.kind == Interval::None; }
};

// The interval state a run resumed inside a stage continues with (bit-identical restarts).
json schedule_json(const std::vector<Instance>& inst) {
  json out = json::object();
  for (const auto& c : inst) {
    json ph = json::array();
    for (const auto& i : c.phase_interval) ph.push_back(i.last);
    out[c.id] = {{"last", c.interval.last}, {"phase_last", ph}, {"coupled_at", c.coupled_at}};
  }
  return out;
}
void schedule_from(const json& j, std::vector<Instance>& inst) {
  for (auto& c : inst) {
    if (!j.contains(c.id)) continue;
    const json& e = j.at(c.id);
    c.interval.last = e.at("last").get<double>();
    for (std::size_t p = 0; p < kPhases; ++p) c.phase_interval[p].last = e.at("phase_last").at(p).get<double>();
    c.coupled_at = e.at("coupled_at").get<double>();
  }
}

// A fluid couples: advances over the time since its last coupling, which must stay within
// its limit (a CFL number the mesh's compression raised, say): past it, the run stops.
// One coupling of fluid f: the interval checked against its limit, then advance, then its
// solver's statistics of this coupling as one row of /series/fluid_<id> (docs/results.md).
void couple(Instance& c, FluidSolver& f, SimState& s, Recorder& rec) {
  const auto t0 = std::chrono::steady_clock::now();
  const double elapsed = s.time - c.coupled_at;
  const double limit = f.max_time_step(s);
  if (elapsed > limit * (1 + 1e-12)) {
    std::ostringstream o;
    o << c.pointer << "/every: coupling interval " << elapsed << " s at step " << s.step
      << " (t = " << s.time << " s) is above the fluid's limit " << limit
      << " s; couple more often (a smaller every) or take a smaller /dem/dt";
    throw RunError(o.str());
  }
  s.metrics.set_writer(c.id);
  f.advance(s, elapsed);
  f.record(s, rec, "fluid_" + c.id);
  c.coupled_at = s.time;
  c.interval.mark(s);
  c.coupling_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The process's peak resident memory so far (bytes; Linux reports ru_maxrss in KiB).
double peak_rss_bytes() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_maxrss) * 1024.0;
}

json plugins_json(const std::vector<Instance>& inst, const Registry& reg) {
  json out = json::array();
  for (const auto& c : inst) {
    const auto& p = reg.get(c.plugin);
    out.push_back({{"id", c.id}, {"plugin", c.plugin}, {"version", p.info.version},
                   {"library", p.library}});
  }
  return out;
}

// The scene's time scales, as the active components know them (after their stage_begin):
// logged, stored under /time_scales/<stage> (one attribute a scale, in s), and each
// component's verdict on them printed as a warning even in a quiet run.
template <class Log>
// The stage's time scales (logged, and stored in results.h5) and the components' verdicts
// on them: a verdict beginning with "advice: " is logged, any other printed as a warning.
void report_time_scales(const std::vector<Instance*>& active,
                        const std::vector<TimeStepEstimate>& critical, const SimState& s,
                        Recorder& rec, const Log& log, bool quiet, StageProbe& probe) {
  std::vector<TimeScale> all;
  if (s.dt > 0) all.push_back({"dem.time_step", s.dt, "the DEM time step of the stage"});
  // A fluid's coupling interval, when it is a number of steps or a time: what its own
  // verdict weighs against its limits (acoustic, drag relaxation).
  for (const Instance* c : active)
    if (dynamic_cast<const FluidSolver*>(c->obj.get())) {
      if (c->interval.kind == Interval::Steps && s.dt > 0)
        all.push_back({"fluid.coupling_interval", c->interval.every * s.dt,
                       c->pointer + "/every/steps = " + std::to_string(std::int64_t(c->interval.every)) +
                           " steps of dt"});
      else if (c->interval.kind == Interval::None && s.dt > 0)
        all.push_back({"fluid.coupling_interval", s.dt, "every step"});
      else if (c->interval.kind == Interval::Time)
        all.push_back({"fluid.coupling_interval", c->interval.every, c->pointer + "/every/time"});
    }
  for (const auto& e : critical)  // the contact models' estimates, named as they name them
    all.push_back({"dem.critical_step." + e.name, e.dt, e.name + " critical time step of the contact model"});
  for (const Instance* c : active)
    for (TimeScale t : c->obj->time_scales(s)) all.push_back(std::move(t));
  const std::string group = "/time_scales/" + s.stage;
  for (const auto& t : all) {
    std::ostringstream o;
    o << "stage '" << s.stage << "': time scale " << t.name << " = " << t.seconds << " s ("
      << t.what << ")";
    log(o.str());
    rec.attribute(group, t.name, t.seconds);
    rec.attribute(group, t.name + ".what", t.what);
  }
  std::string warnings;
  for (const Instance* c : active)
    for (const auto& w : c->obj->assess(all)) {
      const std::string line = c->id + " (" + c->plugin + "): " + w;
      probe.verdicts.push_back(line);
      if (w.rfind("advice: ", 0) == 0) {
        log("stage '" + s.stage + "': " + line);
        continue;
      }
      if (w.rfind("unstable: ", 0) == 0) {  // a limit across components: the stage must not start
        probe.unstable.push_back(w.substr(10));
        continue;
      }
      if (!quiet) std::cerr << "[grainlab] warning: stage '" << s.stage << "': " << line << "\n";
      warnings += (warnings.empty() ? "" : "\n") + line;
    }
  if (!all.empty() || !warnings.empty()) rec.attribute(group, "warnings", warnings);
  probe.scales = all;
}

// Every component's step limit at the stage's start: a fluid's against its coupling
// interval (steps x dt, or its time; a metric interval is checked at each coupling), the
// others' against dt.
void check_component_limits(const std::vector<Instance*>& active, const SimState& s, bool auto_dt) {
  for (const Instance* c : active) {
    const double limit = c->obj->max_time_step(s);
    if (!std::isfinite(limit)) continue;
    const bool fluid = dynamic_cast<const FluidSolver*>(c->obj.get()) != nullptr;
    double taken = s.dt;
    std::string what = auto_dt ? "/dem/dt_fraction" : "/dem/dt";
    if (fluid && c->interval.kind == Interval::Steps) {
      taken = c->interval.every * s.dt;
      what = c->pointer + "/every/steps";
    } else if (fluid && c->interval.kind == Interval::Time) {
      taken = c->interval.every;
      what = c->pointer + "/every/time";
    } else if (fluid && c->interval.kind == Interval::Metric) {
      continue;
    }
    if (taken > limit * (1 + 1e-12)) {
      std::ostringstream o;
      o << what << ": a step of " << taken << " s is above the " << c->plugin
        << " limit of " << limit << " s (component '" << c->id << "', stage '" << s.stage
        << "'); make it smaller";
      throw InputError(o.str());
    }
  }
}

}  // namespace

void run_experiment(const json& doc, const Registry& reg, const RunOptions& opt) {
  namespace fs = std::filesystem;
  fs::create_directories(opt.out_dir);
  const detail::FolderLock folder_lock(opt.out_dir);  // one run writes a folder at a time
  auto log = [&](const std::string& line) {
    if (!opt.quiet) std::cerr << "[grainlab] " << line << "\n";
  };
  // The team follows the cores other processes leave free (thread_governor.hpp).
  detail::ThreadGovernor threads(opt.threads > 0 ? opt.threads : omp_get_max_threads(), opt.adapt_threads,
                                 opt.alternate_threads_every, log);

  SimState s;
  detail::build_scene(doc, s);

  // Components, in graph order (contact models compose in this order).
  std::vector<Instance> inst;
  const json& comps = doc.at("components");
  for (std::size_t k = 0; k < comps.size(); ++k) {
    Instance c;
    c.node = comps[k];
    c.id = c.node.at("id").get<std::string>();
    c.plugin = c.node.at("plugin").get<std::string>();
    c.pointer = "/components/" + std::to_string(k);
    c.category = reg.get(c.plugin).info.category;
    c.obj = reg.create(c.plugin);
    c.interval = Interval::from(c.node);
    c.phase_interval.fill(c.interval);
    inst.push_back(std::move(c));
  }
  auto find = [&](const std::string& id) -> Instance* {
    for (auto& c : inst)
      if (c.id == id) return &c;
    return nullptr;
  };
  for (auto& c : inst) {
    Setup su;
    su.id = c.id;
    su.pointer = c.pointer;
    su.params = Params(c.node.value("params", json::object()), c.pointer + "/params");
    su.state = &s;
    const json uses = c.node.value("uses", json::object());
    su.use = [&, uses, ptr = c.pointer](const std::string& role) -> Component* {
      if (!uses.contains(role)) return nullptr;
      Instance* t = find(uses.at(role).get<std::string>());
      if (!t) throw InputError(ptr + "/uses/" + role + ": no component with that id");
      return t->obj.get();
    };
    su.log = [&, id = c.id](const std::string& m) { log(id + ": " + m); };
    s.metrics.set_writer(c.id);
    try {
      c.obj->setup(su);
    } catch (const InputError&) {
      throw;  // its messages name the JSON pointer already
    } catch (const PluginError&) {
      throw;
    } catch (const std::exception& e) {  // say whose setup failed: "contact/xyz: ..."
      throw RunError(c.plugin + ": " + e.what() + " (setting up component '" + c.id + "')");
    }
  }

  // Resume: the state of a checkpoint, and the stage to continue with.
  std::size_t first_stage = 0;
  bool resume_mid_stage = false;
  json resume_ckpt;
  if (!opt.resume.empty()) {
    resume_ckpt = detail::read_checkpoint(opt.resume);
    for (const auto& w : detail::check_same_physics(resume_ckpt, opt.resume, doc, opt.allow_changed,
                                                    opt.allow_changes))
      std::cerr << "[grainlab] warning: resuming with a changed physics, as allowed: " << w << "\n";
    detail::check_results_belong(resume_ckpt, opt.resume, opt.out_dir);
    detail::restore_state(resume_ckpt, s);
    detail::check_resume_fields(resume_ckpt, doc.at("stages").size(), s.particles.size(), s.walls.list.size(), kPhases);
    // A given /dem/dt is the document's (the same as the checkpoint's unless a change was
    // allowed, which must then act); a dt taken from the critical step stays the stage's.
    if (doc.at("dem").contains("dt")) s.dt = doc.at("dem").at("dt").get<double>();
    first_stage = resume_ckpt.at("next_stage").get<std::size_t>();
    resume_mid_stage = resume_ckpt.value("mid_stage", false);
    const json& cs = resume_ckpt.at("components");
    for (auto& c : inst)
      if (cs.contains(c.id)) c.obj->load(cs.at(c.id));
    log("resumed from " + opt.resume + " at stage " + std::to_string(first_stage) + ", t = " +
        std::to_string(s.time) + " s");
  }

  // A resumed run continues the results file it finds in --out, without the rows the
  // interrupted run wrote after its checkpoint; a new --out starts a new file.
  const bool append = !opt.resume.empty() && fs::exists(fs::path(opt.out_dir) / "results.h5");
  Hdf5Recorder rec(opt.out_dir, append);
  if (append) {
    const json rows = resume_ckpt.value("series_rows", json::object());
    for (const auto& g : rec.series_groups())
      rec.truncate_series(g, rows.contains(g) ? rows.at(g).get<std::size_t>() : 0);
  }
  rec.write_metadata(doc, plugins_json(inst, reg));
  DemEngine engine(s, detail::engine_options(doc));
  const json& dem = doc.at("dem");
  const double dt_safety = dem.value("dt_safety", 0.25);
  const bool auto_dt = !dem.contains("dt");
  const double dt_fraction = dem.value("dt_fraction", 0.2);
  const bool allow_unsafe = dem.value("allow_unsafe_dt", false);
  const json outputs = doc.value("outputs", json::object());
  const std::int64_t snap_every = outputs.value("snapshots_every_steps", std::int64_t(0));
  const std::int64_t flush_every = outputs.value("flush_every_steps", std::int64_t(20000));
  const bool checkpoints = outputs.value("checkpoint", true);
  rec.set_snapshot_wall_contacts(outputs.value("snapshot_wall_contacts", false));

  g_interrupted = false;
  g_checkpoint_requested = false;
  // SIGTERM (what a batch scheduler sends at its time limit) like Ctrl-C: a checkpoint,
  // results flushed, exit 1 with the --resume command.
  auto old_handler = std::signal(SIGINT, on_sigint);
  auto old_term = std::signal(SIGTERM, on_sigint);
  auto old_usr1 = std::signal(SIGUSR1, on_sigusr1);
  struct RestoreSignal {
    decltype(old_handler) h, t, u;
    ~RestoreSignal() {
      std::signal(SIGINT, h);
      std::signal(SIGTERM, t);
      std::signal(SIGUSR1, u);
    }
  } restore_signal{old_handler, old_term, old_usr1};

  // A checkpoint: at a stage end (next_stage = si + 1) or inside stage si.
  auto write_ckpt = [&](const fs::path& path, std::size_t next_stage, bool mid, double stage_t0) {
    detail::Checkpoint ck;
    ck.state = &s;
    ck.next_stage = next_stage;
    ck.mid_stage = mid;
    ck.stage_step = s.stage_step;
    ck.stage_t0 = stage_t0;
    ck.history = engine.save_history();
    ck.components = json::object();
    for (auto& c : inst) ck.components[c.id] = c.obj->save();
    ck.config = doc;
    ck.fingerprint = detail::checkpoint_fingerprint(doc, next_stage, mid);
    ck.results_run_id = rec.run_id();
    rec.flush();
    ck.schedule = schedule_json(inst);
    ck.series_rows = json::object();
    for (const auto& g : rec.series_groups()) ck.series_rows[g] = rec.series_rows(g);
    detail::write_checkpoint(path.string(), ck);
    return path.string();
  };

  const json& stages = doc.at("stages");
  bool history_loaded = false;
  double particle_steps = 0, loop_seconds = 0;  // throughput of the stepping loops
  for (std::size_t si = first_stage; si < stages.size(); ++si) {
    const json& st = stages[si];
    const std::string sptr = "/stages/" + std::to_string(si);
    const auto stage_wall0 = std::chrono::steady_clock::now();
    const double build_seconds0 = engine.stats().build_seconds;
    StageProbe probe;
    probe.index = si;
    probe.stage = st.at("name").get<std::string>();
    s.stage = st.at("name").get<std::string>();
    const bool continuing = resume_mid_stage && si == first_stage;  // resumed inside it
    s.stage_step = continuing ? resume_ckpt.at("stage_step").get<std::int64_t>() : 0;
    const double stage_t0 = continuing ? resume_ckpt.at("stage_t0").get<double>() : s.time;
    s.metrics.new_stage();
    s.metrics.set_writer("scheduler");
    s.metrics["stage_index"] = double(si);

    // Active components, by category.
    std::vector<Instance*> active;
    std::vector<ContactModel*> contacts;
    std::vector<std::pair<Instance*, Servo*>> servos;
    std::vector<std::pair<Instance*, Sink*>> sinks;
    std::vector<std::pair<Instance*, FluidSolver*>> fluids;
    std::vector<std::pair<Instance*, Generator*>> generators;
    const auto ids = st.at("components").get<std::vector<std::string>>();
    for (auto& c : inst) {
      if (std::find(ids.begin(), ids.end(), c.id) == ids.end()) continue;
      active.push_back(&c);
      if (auto* m = dynamic_cast<ContactModel*>(c.obj.get())) contacts.push_back(m);
      if (auto* m = dynamic_cast<Servo*>(c.obj.get())) servos.emplace_back(&c, m);
      if (auto* m = dynamic_cast<Sink*>(c.obj.get())) sinks.emplace_back(&c, m);
      if (auto* m = dynamic_cast<FluidSolver*>(c.obj.get())) fluids.emplace_back(&c, m);
      if (auto* m = dynamic_cast<Generator*>(c.obj.get())) generators.emplace_back(&c, m);
    }
    for (const auto& id : ids)
      if (!find(id)) throw InputError(sptr + "/components: no component with id '" + id + "'");
    s.fluid = fluids.empty() ? nullptr : fluids.front().second;

    // Materials of this stage, then the models' pair tables.
    detail::apply_materials(doc, st.contains("materials") ? &st.at("materials") : nullptr, s);
    if (!continuing)
      for (auto& [c, g] : generators) {
        s.metrics.set_writer(c->id);
        g->generate(s);
        // Ids key the contact history: two grains with one id never touch each other.
        std::set<std::int64_t> ids;
        for (std::int64_t id : s.particles.id)
          if (!ids.insert(id).second)
            throw InputError(c->pointer + ": after it generated in stage '" + s.stage + "', particle id " +
                             std::to_string(id) + " appears twice; a generator must not run again on grains "
                             "that exist (remove it from the later stage) and ids must be unique");
      }
    detail::refuse_rigid_grains(s);
    for (ContactModel* m : contacts) m->materials_changed(s.materials, s.walls);
    engine.set_contact_models(contacts);
    if (!history_loaded && !resume_ckpt.is_null()) {
      engine.load_history(resume_ckpt.at("history"));
      history_loaded = true;
    }

    // Time step: given (/dem/dt), or dt_fraction x the smallest critical step of the
    // stage's contact models (a stage without any keeps the last one), taken at the stage's
    // start: a run resumed inside the stage keeps the checkpoint's.
    std::vector<TimeStepEstimate> critical;  // every contact model's, for both uses below
    for (ContactModel* m : contacts)
      for (const auto& e : m->critical_time_steps(s)) critical.push_back(e);
    if (auto_dt && !continuing) {
      double crit = std::numeric_limits<double>::infinity();
      std::string which;
      for (const auto& e : critical)
        if (e.dt > 0 && e.dt < crit) { crit = e.dt; which = e.name; }
      if (std::isfinite(crit)) {
        s.dt = dt_fraction * crit;
        std::ostringstream o;
        o << "stage '" << s.stage << "': dt = " << s.dt << " s = " << dt_fraction << " x the "
          << which << " critical time step (/dem/dt_fraction)";
        log(o.str());
      }
    }
    // Time-step guard.
    for (const auto& e : critical) {
      std::ostringstream o;
      o << "stage '" << s.stage << "': " << e.name << " critical time step " << e.dt
        << " s; dt = " << s.dt << " s = " << s.dt / e.dt << " of it";
      log(o.str());
      if (e.dt > 0 && s.dt > dt_safety * e.dt && !allow_unsafe) {
        std::ostringstream err;
        err << (auto_dt ? "/dem/dt_fraction: dt = " : "/dem/dt: ") << s.dt << " s is above "
            << dt_safety << " x the " << e.name << " critical time step (" << e.dt
            << " s) of stage '" << s.stage << "'; use ";
        if (auto_dt) err << "a dt_fraction <= " << dt_safety;
        else err << "dt <= " << dt_safety * e.dt << " s";
        err << ", or set /dem/allow_unsafe_dt to true to run anyway";
        if (opt.probe_only) probe.unstable.push_back(err.str());
        else throw InputError(err.str());
      }
    }

    // The components begin on the forces of the stage's start state (a servo reads the
    // walls' stress there): a run resumed from a stage-end checkpoint has no forces yet.
    if (!continuing) engine.setup_forces();
    for (Instance* c : active) {
      s.metrics.set_writer(c->id);
      if (!opt.probe_only) {
        c->obj->stage_begin(s);
        continue;
      }
      try {  // a probe on a state the stage was not meant to start from (unconsolidated)
        c->obj->stage_begin(s);
      } catch (const std::exception& e) {
        probe.not_judged = c->id + ": " + e.what();
      }
    }
    probe.particles = s.particles.size();
    if (!probe.not_judged.empty()) {
      if (opt.on_probe) opt.on_probe(probe);
      continue;
    }
    report_time_scales(active, critical, s, rec, log, opt.quiet, probe);
    if (!opt.probe_only && !probe.unstable.empty()) throw InputError(probe.unstable);
    if (opt.probe_only) {
      try {
        check_component_limits(active, s, auto_dt);
      } catch (const InputError& e) {
        for (const auto& m : e.messages) probe.unstable.push_back(m);
      }
      if (opt.on_probe) opt.on_probe(probe);
      for (Instance* c : active) {
        s.metrics.set_writer(c->id);
        c->obj->stage_end(s);
      }
      continue;  // no step: the next stage is judged on this one's start state
    }
    check_component_limits(active, s, auto_dt);
    const auto cond = detail::parse_end_condition(st.at("until"), sptr + "/until");
    const std::int64_t max_steps = st.value("max_steps", std::int64_t(-1));
    if (!cond.bounded && max_steps < 0 && !opt.probe_only)
      std::cerr << "[grainlab] warning: stage '" << s.stage << "' (" << sptr << ") has no upper bound on its steps: it "
                << "ends only when " << cond.text << "; give " << sptr << "/max_steps (or a steps or time "
                << "condition under any) so that a condition that never holds cannot run forever\n";
    const bool continue_at_max = st.value("on_max_steps", std::string("fail")) == "continue";
    log("stage '" + s.stage + "' until " + cond.text + " (" + std::to_string(s.particles.size()) +
        " particles)");

    // The fluids couple once at the stage's start (dt = 0: their loads for the first
    // steps), then the forces at the start state (springs do not advance) again, since a
    // component's stage_begin may change materials (consolidation's mu_s); then the first
    // records. A run resumed inside a stage keeps the checkpoint's forces, loads and
    // interval marks instead (exactly those of the uninterrupted run) and records nothing
    // new at its start.
    if (continuing) {
      schedule_from(resume_ckpt.value("schedule", json::object()), inst);
    } else {
      for (auto& [c, f] : fluids) {
        c->coupled_at = s.time;
        couple(*c, *f, s, rec);
      }
      for (Instance* c : active)
        for (auto& i : c->phase_interval) i.mark(s);
      engine.setup_forces();
    }
    // The load each wall carries (N) and its impulse over the stage so far (N s: the
    // momentum the walls took, e.g. a fluid's push summed whatever the coupling interval).
    // And how many particles touch it. The scheduler's metrics are written at every step:
    // claimed once (metrics.hpp, Handle).
    s.metrics.set_writer("scheduler");
    struct WallMetrics {
      Metrics::Handle force[3], impulse[3], contacts;
    };
    std::vector<WallMetrics> wall_metrics;
    for (const auto& w : s.walls.list) {
      WallMetrics& k = wall_metrics.emplace_back();
      for (int d = 0; d < 3; ++d) {
        k.force[d] = s.metrics["wall_force_" + w.name + "_" + "xyz"[d]].claim();
        k.impulse[d] = s.metrics["wall_impulse_" + w.name + "_" + "xyz"[d]].claim();
        if (!continuing) k.impulse[d].set(0.0);
      }
      k.contacts = s.metrics["wall_contacts_" + w.name].claim();
    }
    Metrics::Handle time_m = s.metrics["time"].claim(), stage_time_m = s.metrics["stage_time"].claim(),
                    step_m = s.metrics["step"].claim(), stage_step_m = s.metrics["stage_step"].claim(),
                    energy_m = s.metrics["kinetic_energy"].claim(),
                    overlap_m = s.metrics["max_overlap_fraction"].claim(),
                    contacts_m = s.metrics["contacts"].claim();
    // The kinetic energy the force pass summed as it kicked, unless an action after the
    // kick may change the velocities (the Stepper knows, once its actions are added below;
    // servos move walls only). The stage's first publish, before any kick, takes the pass.
    bool energy_from_kick = false;
    auto publish = [&] {
      time_m.set(s.time);
      stage_time_m.set(s.time - stage_t0);
      step_m.set(double(s.step));
      stage_step_m.set(double(s.stage_step));
      energy_m.set(energy_from_kick ? engine.kinetic_energy_after_kick() : engine.kinetic_energy());
      overlap_m.set(engine.max_overlap_fraction());
      contacts_m.set(double(engine.stats().contacts));
      for (std::size_t k = 0; k < s.walls.list.size(); ++k) {
        for (int d = 0; d < 3; ++d) wall_metrics[k].force[d].set(s.walls.list[k].force[d]);
        wall_metrics[k].contacts.set(double(s.walls.list[k].contacts));
      }
    };
    auto add_impulse = [&] {
      for (std::size_t k = 0; k < s.walls.list.size(); ++k)
        for (int d = 0; d < 3; ++d) wall_metrics[k].impulse[d].add(s.walls.list[k].force[d] * s.dt);
    };
    s.metrics.set_writer("scheduler");
    publish();
    for (auto& [c, sink] : sinks) {
      s.metrics.set_writer(c->id);
      sink->every_step(s);
      if (!continuing) {
        sink->observe(s, rec);
        c->interval.mark(s);
      }
    }

    // The stage's step: the components in their phases.
    Stepper stepper(engine, s, true);  // nothing below changes the particles between steps
    for (auto& [c, f] : fluids)
      stepper.add(Phase::pre_force, [c = c, f = f, &rec](SimState& st) {
        if (c->every_step() || c->interval.due(st)) couple(*c, *f, st, rec);
      });
    // (servos, metrics and sinks read the particles only: false, they leave them unchanged)
    for (auto& [c, sv] : servos)
      stepper.add(Phase::end_of_step, [c = c, sv = sv](SimState& st) {
        st.metrics.set_writer(c->id);
        sv->control(st, StressReader(st));
      }, false);
    for (Instance* c : active)
      for (Phase p : c->obj->phases())
        stepper.add(p, [c, p](SimState& st) {
          Interval& i = c->phase_interval[std::size_t(p)];
          if (c->every_step() || i.due(st)) {
            st.metrics.set_writer(c->id);
            c->obj->at_phase(p, st);
            i.mark(st);
          }
        });
    stepper.add(Phase::end_of_step, [&](SimState&) {
      s.metrics.set_writer("scheduler");
      add_impulse();
      publish();
    }, false);
    stepper.add(Phase::end_of_step, [&](SimState& st) {
      for (auto& [c, sink] : sinks) {
        st.metrics.set_writer(c->id);
        sink->every_step(st);
      }
      for (auto& [c, sink] : sinks)
        if (c->interval.due(st)) {
          st.metrics.set_writer(c->id);
          sink->observe(st, rec);
          c->interval.mark(st);
        }
    }, false);

    energy_from_kick = !stepper.may_change_after_kick();

    detail::Progress progress(s.stage, opt.quiet);
    threads.stage_begin();
    const auto loop_t0 = std::chrono::steady_clock::now();
    const std::int64_t loop_step0 = s.step;
    auto fluid_seconds = [&] {
      double sum = 0;
      for (auto& [c, f] : fluids) sum += c->coupling_seconds;
      return sum;
    };
    const double fluid_seconds0 = fluid_seconds();

    if (!(s.dt > 0) && !cond.done(s, s.time - stage_t0))
      throw InputError("/dem/dt: not given, and stage '" + s.stage + "' (" + sptr +
                       ") has no contact model to take the critical time step from; give "
                       "/dem/dt or add the contact models to the stage");
    // A metric the end condition reads must be published: a misspelled name never fires.
    auto check_published = [&] {
      for (const auto& [name, where] : cond.metrics)
        if (!s.metrics.count(name)) {
          std::string have;
          for (const auto& kv : s.metrics) have += (have.empty() ? "" : ", ") + kv.first;
          throw InputError(where + ": no component of stage '" + s.stage + "' has published the metric '" + name +
                           "' in " + std::to_string(s.stage_step) + " steps; published: " + have +
                           " (docs/results.md, \"Metrics\")");
        }
    };
    while (!cond.done(s, s.time - stage_t0)) {
      if (max_steps >= 0 && s.stage_step >= max_steps) {
        // max_steps before the grace below: an unpublished metric is still the cause
        if (s.stage_step > 0) check_published();
        if (continue_at_max) {
          log("stage '" + s.stage + "' reached max_steps before " + cond.text + "; continuing");
          break;
        }
        rec.flush();
        throw RunError(sptr + "/max_steps: stage '" + s.stage + "' reached " +
                       std::to_string(max_steps) + " steps before " + cond.text +
                       "; results so far are in " + rec.path());
      }
      stepper.step();
      threads.tick(s.step);
      // A metric the end condition reads must be published by then: the sinks that
      // publish at intervals have had kMetricGrace steps (a misspelled name never fires).
      if (s.stage_step == kMetricGrace) check_published();
      if (snap_every > 0 && s.step % snap_every == 0) rec.snapshot(s, s.stage);
      if (flush_every > 0 && s.step % flush_every == 0) rec.flush();
      progress.update(cond.progress(s, s.time - stage_t0), s.step);
      const bool asked = g_checkpoint_requested.exchange(false) ||
                         std::find(opt.checkpoint_at_steps.begin(), opt.checkpoint_at_steps.end(),
                                   s.step) != opt.checkpoint_at_steps.end();
      if (asked || g_interrupted) {
        const auto path = write_ckpt(fs::path(opt.out_dir) / ("checkpoint_step" + std::to_string(s.step) + ".cbor"),
                                     si, true, stage_t0);
        log("checkpoint at step " + std::to_string(s.step) + ": " + path);
        if (g_interrupted) {
          rec.snapshot(s, "interrupted");
          rec.flush();
          throw RunError("interrupted at step " + std::to_string(s.step) + " (stage '" + s.stage +
                         "'); results flushed to " + rec.path() + "; continue with --resume " + path);
        }
      }
    }
    progress.finish(s.step);
    const double stage_loop =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - loop_t0).count();
    loop_seconds += stage_loop;
    particle_steps += double(s.step - loop_step0) * double(s.particles.size());
    const double stage_fluid = fluid_seconds() - fluid_seconds0;
    const double stage_rebuild = engine.stats().build_seconds - build_seconds0;
    for (auto& [c, sink] : sinks) {
      s.metrics.set_writer(c->id);
      sink->observe(s, rec);
    }
    for (Instance* c : active) {
      s.metrics.set_writer(c->id);
      c->obj->stage_end(s);
    }
    // What the stage cost this process (docs/results.md, /series/stages): the comparison
    // report's cost columns. A resumed stage's row covers the resumed part only.
    rec.row("stages", {{"stage_index", double(si)},
                       {"step", double(s.step)},
                       {"stage_steps", double(s.step - loop_step0)},
                       {"time", s.time},
                       {"particles", double(s.particles.size())},
                       {"contacts", double(engine.stats().contacts)},
                       {"wall_time", std::chrono::duration<double>(std::chrono::steady_clock::now() - stage_wall0).count()},
                       {"loop_time", stage_loop},
                       {"fluid_time", stage_fluid},
                       {"rebuild_time", stage_rebuild},
                       {"peak_rss", peak_rss_bytes()},
                       {"threads", double(threads.max_threads())},
                       {"mean_threads", threads.mean_threads()},
                       {"thread_changes", double(threads.changes())}});
    rec.snapshot(s, s.stage);
    rec.flush();
    if (checkpoints)
      write_ckpt(fs::path(opt.out_dir) / ("checkpoint_" + std::to_string(si) + "_" + s.stage + ".cbor"),
                 si + 1, false, stage_t0);
    std::ostringstream o;
    o << "stage '" << s.stage << "' done at step " << s.step << ", t = " << s.time
      << " s; neighbour rebuilds " << engine.stats().rebuilds << " (this stage's took "
      << std::setprecision(3) << stage_rebuild << std::setprecision(6) << " s), candidate pairs "
      << engine.stats().pairs << ", contacts " << engine.stats().contacts << " + "
      << engine.stats().wall_contacts << " on walls; kicks and drifts in the force pass "
      << engine.stats().deferred_drifts;
    if (threads.changes() > 0)
      o << "; OpenMP threads " << threads.mean_threads() << " on average (at most " << threads.max_threads()
        << ", " << threads.changes() << " change(s) while other processes held cores)";
    log(o.str());
    // Where the memory is (docs/performance.md, "Memory and size"): the engine's arrays by
    // structure, against the process's peak resident set.
    std::ostringstream mem;
    mem << std::fixed << std::setprecision(1) << "engine arrays (MB):";
    std::size_t engine_total = 0;
    for (const auto& [name, bytes] : engine.memory_bytes()) {
      mem << " " << name << " " << double(bytes) / 1e6 << ",";
      engine_total += bytes;
    }
    mem << " total " << double(engine_total) / 1e6 << "; peak RSS " << peak_rss_bytes() / 1e6;
    log(mem.str());
  }
  rec.flush();
  // The last line: throughput of the stepping loops (output and set-up excluded).
  if (!opt.probe_only)
    std::printf("particle-steps/s: %.4g\n", loop_seconds > 0 ? particle_steps / loop_seconds : 0.0);
  std::fflush(stdout);
}

}  // namespace grainlab
