#pragma once
// The plugin categories. Each interface takes whole batches (all contacts, all cells,
// all particles), never one virtual call per item.
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "grainlab/contact_batch.hpp"
#include "grainlab/params.hpp"
#include "grainlab/recorder.hpp"
#include "grainlab/state.hpp"

namespace grainlab {

class Component;

// A time scale of the scene that a component knows (s): the DEM critical step (contact
// models), the fluid's acoustic times and the pore pressure diffusion time (fluids), the
// grains' drag relaxation time (drag laws), the loading's duration (servos). Names are
// "<area>.<what>", e.g. "fluid.pore_pressure_diffusion"; docs/time-scales.md lists them.
// The scheduler prints them at each stage's start and stores them in results.h5
// (/time_scales/<stage>).
struct TimeScale {
  std::string name;
  double seconds = 0;
  std::string what;  // one line: what it is and from which quantities
};

// What a component receives once, after construction.
struct Setup {
  std::string id;              // the component's id in the graph
  std::string pointer;         // its JSON pointer, e.g. /components/3
  Params params;               // resolved (defaults filled, overrides applied)
  SimState* state = nullptr;
  // The component referenced under `role` in its "uses" map (nullptr if not given).
  std::function<Component*(const std::string& role)> use;
  std::function<void(const std::string&)> log;  // one line to the run log
};

// The named phases of one DEM step, in their order (as LAMMPS fixes' initial_integrate,
// post_force, end_of_step). grainlab/stepper.hpp runs them; docs/stepping.md lists what
// the engine and each category do in each.
enum class Phase {
  initial_integrate,  // engine: v += dt/2 a, x += dt v, walls move, clocks advance
  post_integrate,     // engine: neighbour list updated when anything moved > skin/2
  pre_force,          // fluids couple (at their intervals) and set the particles' external loads
  post_force,         // engine has summed gravity, external loads and contact forces
  final_integrate,    // engine: v += dt/2 a
  end_of_step,        // engine health check; servos, metrics, sinks
};
inline constexpr std::size_t kPhases = 6;
const char* phase_name(Phase p);

class Component {
 public:
  virtual ~Component() = default;
  virtual void setup(Setup&) {}
  virtual void stage_begin(SimState&) {}
  virtual void stage_end(SimState&) {}
  // Checkpoint of internal state (servo integrators, sink counters...).
  virtual json save() const { return json::object(); }
  virtual void load(const json&) {}
  // Phases of every step at which at_phase() runs, at the component's `every` interval
  // (every step if none). The categories' own calls (a fluid's advance, a servo's control,
  // a sink's observe) are placed by the stepper and need no phase here.
  virtual std::vector<Phase> phases() const { return {}; }
  virtual void at_phase(Phase, SimState&) {}
  // The largest step this component can take (s) in the current state; +inf: no limit.
  // A fluid's is its coupling interval's limit (CFL or similar); the others' the DEM step's.
  virtual double max_time_step(const SimState&) const;
  // The scene's time scales this component knows, at the start of a stage (after every
  // stage_begin).
  virtual std::vector<TimeScale> time_scales(const SimState&) const { return {}; }
  // Given every active component's time scales: warnings (one line each) when this
  // component's model is far more than the scene needs, or too crude for it.
  virtual std::vector<std::string> assess(const std::vector<TimeScale>& all) const {
    (void)all;
    return {};
  }
};

// ---- contact -------------------------------------------------------------------------
struct HistoryDecl {
  std::string name;  // e.g. "dt_x" (tangential spring), "mr_x" (rolling spring moment)
};

struct TimeStepEstimate {
  std::string name;  // "Rayleigh", "Hertz"
  double dt = 0;     // critical time step (s)
};

class ContactModel : public Component {
 public:
  // Per-pair history columns this model keeps (framework-owned storage).
  virtual std::vector<HistoryDecl> history() const { return {}; }
  // Materials changed (setup or a stage's overrides): rebuild pair tables.
  virtual void materials_changed(const Materials&, const Walls&) {}
  // Accumulates into the batch outputs. Models compose in graph order: a rolling model
  // reads fn and kn written by the normal model before it.
  virtual void compute(ContactBatch& batch, std::size_t history_base) = 0;
  // Critical time steps for the scene, used by the framework's time-step guard.
  virtual std::vector<TimeStepEstimate> critical_time_steps(const SimState&) const { return {}; }
};

// ---- drag ----------------------------------------------------------------------------
// Inputs per item (cell or particle): fluid fraction a_f, particle diameter d_p, slip speed
// |u_f - v_p|. Output: the interphase momentum exchange coefficient beta (kg/m^3/s),
// such that the force per unit volume is beta (u_f - v_p).
struct DragInput {
  std::span<const double> a_f, d_p, slip;
  double rho_f = 0, mu_f = 0;
};
class DragLaw : public Component {
 public:
  virtual void beta(const DragInput& in, std::span<double> beta) const = 0;
};

// ---- fluid ---------------------------------------------------------------------------
// In the pre_force phase at its `every` interval (steps, time or a metric), and once at a
// stage's start with dt = 0: advances the fluid over dt, the time since its last coupling,
// to the particles' current positions, and sets its loads on the grains in the particle
// fields kExternalForce / kExternalTorque (particles.hpp). The engine adds those to every
// force pass, so they act until the next coupling. max_time_step() limits the interval.
class FluidSolver : public Component, public PorePressureSource {
 public:
  virtual void advance(SimState& s, double dt) = 0;
  // At every particle snapshot, the fluid's cell fields of its last coupling under `group`
  // (/snapshots/<k>/fluid): node coordinates per axis and cell-centred datasets, laid out
  // as docs/results.md says so that snapshots.xdmf shows them. Nothing for a fluid
  // without cells.
  virtual void write_fields(const SimState&, Recorder&, const std::string& group) const {
    (void)group;
  }
  // After every coupling: the solver's statistics of that coupling (iterations, residuals,
  // steps, failures) as one row of the series `group` (fluid_<id>). Nothing by default.
  virtual void record(const SimState&, Recorder&, const std::string& group) const { (void)group; }
};

// ---- servo ---------------------------------------------------------------------------
class Servo : public Component {
 public:
  // Sets wall speeds (and may publish metrics) from the stresses it reads. Called every
  // step while its stage is active, after the step's kick: it must not change the
  // particles (the scheduler's kinetic_energy is the one the kick summed).
  virtual void control(SimState& s, const StressReader& stress) = 0;
};

// ---- sink ----------------------------------------------------------------------------
class Sink : public Component {
 public:
  // Reads the state and writes records. Called at its interval and at stage ends.
  virtual void observe(const SimState& s, Recorder& out) = 0;
  // Cheap metrics for end conditions may be published every step instead.
  virtual void every_step(SimState&) {}
};

// ---- generator -----------------------------------------------------------------------
class Generator : public Component {
 public:
  // Adds particles (and may set walls) to the state.
  virtual void generate(SimState& s) = 0;
};

}  // namespace grainlab
