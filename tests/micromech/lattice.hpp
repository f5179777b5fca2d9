#pragma once
// A simple cubic lattice of n^3 equal spheres in a cuboid cell, loaded by axial forces
// F = (Fx, Fy, Fz): every contact along axis a (particle pairs and walls) carries F_a.
// Each particle is in equilibrium, and the exact average stress is
//   sigma_aa = F_a n^2 / (area of the face normal to a),   off-diagonal 0.
#include <array>
#include <vector>

#include "grainlab/micromech/contact_set.hpp"

namespace synth {

struct Lattice {
  int n = 4;
  double r = 0.5e-3;        // radius (m)
  double overlap = 2e-6;    // particle-particle overlap
  double wall_overlap = 1e-6;
  std::array<double, 3> F{1.0, 2.0, 4.0};

  double spacing() const { return 2 * r - overlap; }
  // Box length: n-1 spacings plus the two centre-to-wall distances.
  double length() const { return (n - 1) * spacing() + 2 * (r - wall_overlap); }
  double volume() const { return length() * length() * length(); }
  double lo() const { return 0.0; }
  // Centre coordinate of lattice index k along any axis.
  double centre(int k) const { return (r - wall_overlap) + k * spacing(); }
  int id(int a, int b, int c) const { return (a * n + b) * n + c; }
  double exact_stress(int axis) const { return F[axis] * n * n / (length() * length()); }

  // Particle pairs: n from j to i, i the upper neighbour along the axis; b = x_i - x_j.
  grainlab::micromech::ContactSet pairs() const {
    grainlab::micromech::ContactSet c;
    for (int axis = 0; axis < 3; ++axis)
      for (int k = 0; k < n * n * (n - 1); ++k) {
        double v[3] = {0, 0, 0};
        v[axis] = 1;
        c.push(v[0], v[1], v[2], F[axis], 0, 0, 0, spacing() * v[0], spacing() * v[1],
               spacing() * v[2]);
      }
    return c;
  }
  // Wall contacts: 2 n^2 per axis, n the wall normal (into the domain), b = (r - overlap) n.
  grainlab::micromech::ContactSet walls() const {
    grainlab::micromech::ContactSet c;
    const double d = r - wall_overlap;
    for (int axis = 0; axis < 3; ++axis)
      for (int side : {1, -1})
        for (int k = 0; k < n * n; ++k) {
          double v[3] = {0, 0, 0};
          v[axis] = side;
          c.push(v[0], v[1], v[2], F[axis], 0, 0, 0, d * v[0], d * v[1], d * v[2]);
        }
    return c;
  }
};

}  // namespace synth
