#pragma once
// What the generators share: the box they fill (`lo` and `hi` when given, else the
// scene's cuboid cell) and the material of their grains.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "grainlab/errors.hpp"
#include "grainlab/params.hpp"
#include "grainlab/state.hpp"

namespace grainlab::generator {

struct Box {
  std::vector<double> lo, hi;  // empty: the cell's

  // Reads the optional lo/hi parameters (checked: 3 numbers each, hi > lo on every axis).
  void read(const Params& p, const std::string& ptr) {
    if (!p.has("lo") || p.nums("lo").empty()) return;
    lo = p.nums("lo");
    hi = p.nums("hi");
    if (lo.size() != 3 || hi.size() != 3) throw InputError(ptr + "/lo: lo and hi need 3 numbers each");
    for (int a = 0; a < 3; ++a)
      if (!(hi[a] > lo[a])) throw InputError(ptr + "/hi: must exceed lo on every axis");
  }

  // The corners to fill in this scene (a cell is present only with all six walls).
  std::pair<std::array<double, 3>, std::array<double, 3>> corners(const SimState& s, const std::string& ptr) const {
    std::array<double, 3> l{}, h{};
    if (!lo.empty()) {
      for (int a = 0; a < 3; ++a) { l[a] = lo[a]; h[a] = hi[a]; }
    } else if (s.walls.cell.present) {
      for (int a = 0; a < 3; ++a) { l[a] = s.walls.lo(a); h[a] = s.walls.hi(a); }
    } else {
      throw InputError(ptr + "/lo: no cuboid cell in the scene; give the box as lo and hi");
    }
    return {l, h};
  }
};

// The material a generator gives its grains: its index and density, or an error naming
// `ptr`/material when the scene has no material of that name.
struct GrainMaterial {
  std::uint16_t index;
  double density;
};
inline GrainMaterial grain_material(const SimState& s, const std::string& name, const std::string& ptr) {
  const int mat = s.materials.index(name);
  if (mat < 0) throw InputError(ptr + "/material: unknown material '" + name + "'");
  return {static_cast<std::uint16_t>(mat), s.materials.get(static_cast<std::size_t>(mat), "density")};
}

}  // namespace grainlab::generator
