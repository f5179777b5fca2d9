#pragma once
// The contact batch: every candidate pair of the neighbour list, as flat arrays.
// The framework fills identity and geometry; contact plugins read those, keep their history
// columns, and write the force and couple outputs. One call per model per batch per step,
// never one virtual call per contact.
#include <cstdint>
#include <span>
#include <vector>

namespace grainlab {

struct Particles;

// Convention (LIGGGHTS'): forces are those on i from j; n is the unit vector from j to i
// (for a wall: the wall normal); overlap > 0 while touching; v is the relative velocity at
// the contact point v_i - v_j - (R_i w_i + R_j w_j) x n  (wall: v_i - v_wall - R_i w_i x n);
// wr is the relative angular velocity w_i - w_j (wall: w_i).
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

  // Indices of the touching pairs (overlap > 0), ascending: models loop over these only.
  // The framework releases (zeroes) the history of a pair when it stops touching.
  std::span<const std::uint32_t> active;

  // History columns owned by the framework: survive neighbour rebuilds and reordering.
  // A model gets its columns at [history_base, history_base + its declared count).
  std::vector<std::span<double>> history;

  bool touching(std::size_t k) const { return overlap[k] > 0; }
};

}  // namespace grainlab
