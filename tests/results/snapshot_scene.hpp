#pragma once
// A hand-built SimState for the snapshot tests: four spheres on the x axis and three
// candidate pairs, two touching. Values are dyadic fractions so every derived quantity
// (contact point, force vector) is exact in binary and can be compared with ==.
#include <cstdint>
#include <vector>

#include "grainlab/state.hpp"

namespace rt {

struct SnapScene {
  grainlab::SimState s;
  // Contact batch columns (the batch holds spans into these).
  std::vector<std::uint32_t> i{1, 2, 3}, j{0, 1, 2};
  std::vector<double> nx{1, 1, 1}, ny{0, 0, 0}, nz{0, 0, 0};
  // pair 0: centres 1.75 apart, radii 1: overlap 0.25; pair 1: touching too; pair 2: a gap.
  std::vector<double> overlap{0.25, 0.5, -0.75};
  std::vector<double> fn{8.0, 16.0, 0.0};
  std::vector<double> ftx{0, 0, 0}, fty{0.5, -0.25, 0}, ftz{0.125, 0, 0};

  SnapScene() {
    auto& p = s.particles;
    // ids deliberately not the indices, to check i/j are written as ids
    p.id = {10, 11, 12, 13};
    p.x = {0.0, 1.75, 3.25, 6.0};
    p.y = {0.5, 0.5, 0.5, 0.5};
    p.z = {-1.0, -1.0, -1.0, -1.0};
    p.radius = {1.0, 1.0, 1.0, 1.0};
    p.vx = {1, 2, 3, 4};
    p.vy = {0.5, 0.25, 0, -0.5};
    p.vz = {0, 0, 0, 0};
    p.wx = {0, 0, 0, 0};
    p.wy = {1, 0, 0, 0};
    p.wz = {0, 0, 0, 2};
    p.fx = {3, 0, 0, 0};
    p.fy = {4, 0, 0, 0};
    p.fz = {0, 0, 0, 0};
    p.tx = p.ty = p.tz = {0, 0, 0, 0};
    p.mass = p.inertia = p.inv_mass = p.inv_inertia = {1, 1, 1, 1};
    p.material = {0, 0, 0, 0};
    s.time = 0.125;
    s.step = 42;
    s.stage = "shear";
    auto& b = s.pp;
    b.n = i.size();
    b.particles = &s.particles;
    b.i = i, b.j = j, b.nx = nx, b.ny = ny, b.nz = nz, b.overlap = overlap;
    b.fn = fn, b.ftx = ftx, b.fty = fty, b.ftz = ftz;
  }
  SnapScene(const SnapScene&) = delete;
  SnapScene& operator=(const SnapScene&) = delete;
};

}  // namespace rt
