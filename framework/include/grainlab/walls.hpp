#pragma once
// Rigid planar walls. A wall is the plane n.x = offset; particles live on the side
// n.x > offset (n points into the domain). A cell wall moves along n at `speed` (set by a
// servo); a plane may instead have a prescribed motion: a velocity of its point and an
// angular velocity about that point (docs/experiment-graph.md, "Walls").
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace grainlab {

struct Wall {
  std::string name;
  std::array<double, 3> n{0, 0, 1};  // unit normal, into the domain
  double offset = 0;                 // plane position along n (= n . point)
  double speed = 0;                  // normal speed d(offset)/dt: a servo's, or velocity . n
  std::array<double, 3> point{0, 0, 0};  // a point of the plane, carried by its motion
  // Prescribed motion (planes only): the point moves at `velocity`, the plane turns about
  // the point at `omega`. Without it (cell walls) the wall translates along n at `speed`.
  bool prescribed = false;
  std::array<double, 3> velocity{0, 0, 0};  // m/s; its in-plane part: a conveyor's surface
  std::array<double, 3> omega{0, 0, 0};     // rad/s
  std::uint16_t material = 0;
  std::array<double, 3> force{0, 0, 0};  // force the particles exert on the wall (this step)
  double displacement_since_build = 0;   // for the neighbour-list trigger (a bound)
  double reach = 0;  // bound on |x - point| of the particles since the build (rotating walls)
  std::size_t contacts = 0;              // contacts carried this step

  bool rotates() const { return omega[0] != 0 || omega[1] != 0 || omega[2] != 0; }
  // The velocity of the wall's material at x, a point of the plane:
  // speed n + the in-plane part of velocity + omega x (x - point).
  std::array<double, 3> surface_velocity(const std::array<double, 3>& x) const;
  // Moves the wall over dt (velocity Verlet's drift) and adds to displacement_since_build
  // a bound on how far the plane moved at any particle within `reach` of its point.
  void advance(double dt);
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
