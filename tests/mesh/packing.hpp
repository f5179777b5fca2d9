#pragma once
// Test scenes for the mesh library: a random packing of non-overlapping spheres in a box,
// some of them cut by (overlapping) the walls, with radii up to 1.07 cell sizes (the
// paper's 2.5 mm grains in 2.34 mm cells).
#include <cmath>
#include <random>
#include <vector>

#include "grainlab/mesh/structured_mesh.hpp"

namespace grainlab::mesh::scenes {

struct Packing {
  std::vector<double> x, y, z, r;
  std::size_t size() const { return x.size(); }
};

// n spheres, radii uniform in [0.3, 1.07] cell sizes h, centres at least 0.9 r from the
// walls (so up to 0.1 r of a sphere beyond a wall, as grains overlap walls) and apart
// from each other (no sphere-sphere overlap).
inline Packing random_packing(const Box& b, double h, std::size_t n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Packing p;
  while (p.size() < n) {
    const double r = h * (0.3 + 0.77 * u(rng));
    double c[3];
    for (int a = 0; a < 3; ++a) c[a] = b.lo[a] + 0.9 * r + u(rng) * (b.hi[a] - b.lo[a] - 1.8 * r);
    bool free = true;
    for (std::size_t q = 0; q < p.size() && free; ++q)
      free = std::hypot(c[0] - p.x[q], c[1] - p.y[q], c[2] - p.z[q]) >= r + p.r[q];
    if (!free) continue;
    p.x.push_back(c[0]);
    p.y.push_back(c[1]);
    p.z.push_back(c[2]);
    p.r.push_back(r);
  }
  return p;
}

// n spheres as random_packing places them (radii, wall margins) but free to overlap each
// other: as many as a timing needs on a small mesh (18,000 of these radii do not fit in
// 16^3 cells without overlaps). A sphere's overlap cost does not depend on its neighbours.
inline Packing random_cloud(const Box& b, double h, std::size_t n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Packing p;
  while (p.size() < n) {
    const double r = h * (0.3 + 0.77 * u(rng));
    double c[3];
    for (int a = 0; a < 3; ++a) c[a] = b.lo[a] + 0.9 * r + u(rng) * (b.hi[a] - b.lo[a] - 1.8 * r);
    p.x.push_back(c[0]);
    p.y.push_back(c[1]);
    p.z.push_back(c[2]);
    p.r.push_back(r);
  }
  return p;
}

}  // namespace grainlab::mesh::scenes
