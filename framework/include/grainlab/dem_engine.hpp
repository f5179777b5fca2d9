#pragma once
// The DEM engine: linked cells + Verlet list with a skin, contact history kept per pair
// across rebuilds and spatial reordering, velocity Verlet for translation and rotation
// (as LIGGGHTS' nve/sphere), batched contact models, deterministic force gather.
// Results do not depend on the thread count: every reduction has a fixed order.
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "grainlab/component.hpp"
#include "grainlab/state.hpp"

namespace grainlab {

struct EngineOptions {
  double skin = 0;                    // m; 0: 0.1 x smallest diameter
  int sort_every = 10;                // rebuilds between spatial sorts (0 = never)
  double max_overlap_fraction = 0.1;  // of the smaller radius: above it the run stops
  double escape_margin = 0;           // m beyond the bounding walls a particle may go (0: 2 d_max)
};

struct EngineStats {
  std::int64_t rebuilds = 0;
  std::int64_t sorts = 0;
  double build_seconds = 0;     // wall time in neighbour-list builds, all of them so far
  std::size_t pairs = 0;        // candidate pairs in the Verlet list
  std::size_t contacts = 0;     // touching particle-particle pairs, last step
  std::size_t wall_contacts = 0;
  std::size_t chunk = 0;        // particles per chunk of the force pass (from the count)
  // force passes whose threads handed each other their boundary through views and
  // mailboxes (force_pass.cpp, thread_views.hpp) rather than shared arrays
  std::int64_t boundary_views = 0;
  // steps whose first half kick and drift waited for their force pass
  // (initial_integrate(true)), with no pass over the particles of their own
  std::int64_t deferred_drifts = 0;
};

class DemEngine {
 public:
  DemEngine(SimState& s, EngineOptions opt);
  ~DemEngine();
  // The contact models in composition order; allocates their history columns.
  // May be called again (a new stage): history of columns kept by name survives.
  void set_contact_models(std::vector<ContactModel*> models);
  const std::vector<ContactModel*>& contact_models() const;

  // One step with no components, through grainlab/stepper.hpp (the one step order; it
  // checks the state's health at the end).
  void step();
  // The engine's parts of the phases, which the Stepper calls.
  // v += dt/2 a; x += dt v; walls move; clocks advance. defer_to_force_pass: the kick
  // and drift wait for the force pass, whose threads each do their own particles just
  // before packing them (no pass of their own); the neighbour check in between decides
  // from a bound the last pass with the final kick found. For a caller that has changed
  // nothing of the particles since that pass and reads or changes nothing of them before
  // the next one (the Stepper, stepper.hpp). The same bits either way.
  void initial_integrate(bool defer_to_force_pass = false);
  void update_neighbours();        // rebuild when a particle or wall moved > skin/2
  void compute_forces();           // zero, gravity, contacts (batched), gather to particles/walls
  void final_integrate();          // v += dt/2 a
  // compute_forces then final_integrate in one pass over the particles, each chunk's
  // particles kicked once their loads are summed: for a step with nothing between the
  // two (no post_force action). The same bits as the two calls. scan_health: and the
  // health scan's tests on each particle once kicked, for check_health(true).
  void compute_forces_and_kick(bool scan_health = false);
  // Forces at the current state without advancing history (batch dt = 0), as LAMMPS'
  // setup does: at a run's or stage's start, so the first half-kick has its forces.
  void setup_forces();
  // Stops the run (RunError with particle, step and value) on NaN, a particle leaving the
  // domain or an overlap above the allowed fraction.
  // scanned: the last compute_forces_and_kick(true) ran the scan, and nothing has changed
  // the particles since (no action at final_integrate).
  void check_health(bool scanned = false) const;
  void force_rebuild();            // next update_neighbours rebuilds (e.g. after generation)

  // Bytes the engine's long-lived arrays hold (their capacity), by structure, in a fixed
  // order: particles (the state's columns and fields), the Verlet candidates, the contact
  // sets (one arena each, sized to the candidate count), the force pass's work arrays and
  // the rest (positions at the last build, the j-side index). Transients of a neighbour
  // build (the linked cells, the sort) are not included. For the memory accounting of
  // docs/performance.md ("Memory and size"); cheap: no allocation beyond the result.
  std::vector<std::pair<std::string, std::size_t>> memory_bytes() const;

  double kinetic_energy() const;   // translational + rotational
  // The kinetic energy this step's compute_forces_and_kick summed as it kicked, the same
  // bits as kinetic_energy() then, without a pass of its own; kinetic_energy() when this
  // step had no such pass. Only for a caller that knows nothing has changed the
  // velocities since (the scheduler's metric: no component acts after the kick but
  // servos, which move walls).
  double kinetic_energy_after_kick() const;
  double max_overlap_fraction() const;
  const EngineStats& stats() const;
  double skin() const;

  // Checkpoint: contact history keyed by particle ids (framework-owned columns).
  json save_history() const;
  void load_history(const json& j);
 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace grainlab
