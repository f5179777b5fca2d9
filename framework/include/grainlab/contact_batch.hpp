#pragma once
// The contact batch: the touching pairs of one step, as flat arrays.
// The framework fills identity and geometry; contact plugins read those, keep their history
// columns, and write the force and couple outputs. One call per model per batch, never one
// virtual call per contact.
#include <cstdint>
#include <span>
#include <vector>

namespace grainlab {

struct Particles;

// Every pair in a batch touches (overlap > 0; exactly 0 can occur when |x_i - x_j| rounds to
// r_i + r_j, so a model must not divide by the overlap): the framework tests the candidates
// and hands the models only the contacts, in a compact order (by particle i, then j).
// During a step the engine calls each model on consecutive slices of the step's batch (a
// few hundred pairs each, so they stay in cache), possibly from several threads at once:
// compute() must only write the batch it is given and must not open a parallel region of
// its own. Between steps, s.pp and s.pw span the whole step's contacts for readers.
//
// Convention (LIGGGHTS'): forces are those on i from j; n is the unit vector from j to i
// (for a wall: the wall normal); overlap > 0; v is the relative velocity at the contact
// point v_i - v_j - (R_i w_i + R_j w_j) x n  (wall: v_i - v_wall - R_i w_i x n, v_wall the
// wall's surface velocity at the foot of x_i on the plane: Wall::surface_velocity);
// wr is the relative angular velocity w_i - w_j (wall: w_i - the wall's omega).
struct ContactBatch {
  bool wall = false;           // j indexes walls, not particles
  std::size_t n = 0;
  double dt = 0;
  std::size_t n_materials = 0; // pair_type = mat_i * n_materials + mat_j
  const Particles* particles = nullptr;

  std::span<const std::uint32_t> i, j;
  std::span<const std::uint16_t> pair_type;
  std::span<const double> nx, ny, nz, overlap, reff, meff;
  std::span<const double> vx, vy, vz;
  std::span<const double> wrx, wry, wrz;

  // Outputs, zeroed by the framework before the first model of a step.
  // fn: normal force (along n, on i; positive = repulsive); ft: tangential force on i;
  // m: a pure couple on i (j receives -m); kn: the normal secant stiffness (composition).
  std::span<double> fn, ftx, fty, ftz, mx, my, mz, kn;

  // History columns owned by the framework, indexed like the batch: the framework carries
  // each pair's values from step to step (across neighbour rebuilds and particle
  // reordering) and starts a new contact at zero. A model gets its columns at
  // [history_base, history_base + its declared count).
  std::vector<std::span<double>> history;

  bool touching(std::size_t k) const { return overlap[k] > 0; }
};

}  // namespace grainlab
