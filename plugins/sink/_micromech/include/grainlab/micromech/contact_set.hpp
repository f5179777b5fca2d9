#pragma once
// A set of contacts as plain flat arrays: the input of every micromechanics function, so
// tests can feed synthetic sets and sinks adapt ContactBatch to it (gather.hpp).
//
// Per contact c:
//   n  unit normal, from j to i (for a wall: the wall normal, into the domain)
//   fn normal force on i along n (positive = compressive/repulsive)
//   t  tangential force on i (perpendicular to n)
//   b  "branch": x_i - x_j for a particle pair; x_i - (contact point) for a wall contact,
//      so that (1/V) sum_c f^c (x) b^c is the Love-Weber stress with both cases in one sum.
#include <cstddef>
#include <vector>

namespace grainlab::micromech {

struct ContactSet {
  std::vector<double> nx, ny, nz;
  std::vector<double> fn;
  std::vector<double> tx, ty, tz;
  std::vector<double> bx, by, bz;

  std::size_t size() const { return fn.size(); }
  void reserve(std::size_t n);
  void clear();
  void push(double n_x, double n_y, double n_z, double f_n, double t_x, double t_y, double t_z,
            double b_x, double b_y, double b_z);
  // Appends every contact of `o` (e.g. particle pairs followed by wall contacts).
  void append(const ContactSet& o);
};

}  // namespace grainlab::micromech
