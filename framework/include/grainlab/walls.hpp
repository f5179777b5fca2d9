#pragma once
// Rigid planar walls. A wall is the plane n.x = offset; particles live on the side
// n.x > offset (n points into the domain). Walls move along n at a prescribed speed.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace grainlab {

struct Wall {
  std::string name;
  std::array<double, 3> n{0, 0, 1};  // unit normal, into the domain
  double offset = 0;                 // plane position along n
  double speed = 0;                  // d(offset)/dt, set by a servo or prescribed
  std::uint16_t material = 0;
  std::array<double, 3> force{0, 0, 0};  // force the particles exert on the wall (this step)
  double displacement_since_build = 0;   // for the neighbour-list trigger
  std::size_t contacts = 0;              // contacts carried this step
};

// The six walls of a cuboid cell, when the scene has one. index[axis][side]: side 0 = lower
// wall (normal +axis), side 1 = upper wall (normal -axis). -1 where absent.
struct Cell {
  bool present = false;
  std::array<std::array<int, 2>, 3> index{{{-1, -1}, {-1, -1}, {-1, -1}}};
};

struct Walls {
  std::vector<Wall> list;
  Cell cell;
  std::size_t size() const { return list.size(); }
  // Cuboid cell helpers (valid when cell.present and both walls of an axis exist).
  double lo(int axis) const;      // coordinate of the lower wall's face
  double hi(int axis) const;      // coordinate of the upper wall's face
  double length(int axis) const { return hi(axis) - lo(axis); }
  double volume() const { return length(0) * length(1) * length(2); }
  // Normal stress on an axis from the two walls' contact forces, compression positive:
  // the mean of both walls' normal force over the face area.
  double contact_stress(int axis) const;
  // Sets both walls of an axis to approach the centre at `rate` (engineering strain rate,
  // compression positive): each wall moves at rate * L / 2.
  void set_strain_rate(int axis, double rate);
};

}  // namespace grainlab
