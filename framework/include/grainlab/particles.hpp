#pragma once
// Spheres as flat arrays (structure of arrays): the hot loops stream these.
#include <cstdint>
#include <vector>

namespace grainlab {

struct Particles {
  std::vector<std::int64_t> id;  // global id, stable across reordering
  std::vector<double> x, y, z;
  std::vector<double> vx, vy, vz;
  std::vector<double> wx, wy, wz;  // angular velocity
  std::vector<double> fx, fy, fz;  // force accumulated this step
  std::vector<double> tx, ty, tz;  // torque accumulated this step
  std::vector<double> radius, mass, inertia;  // inertia = 0.4 m r^2 for a solid sphere
  std::vector<double> inv_mass, inv_inertia;
  std::vector<std::uint16_t> material;

  std::size_t size() const { return id.size(); }
  void resize(std::size_t n);
  // Appends a solid sphere; mass and inertia follow from radius and density.
  void add(std::int64_t gid, double px, double py, double pz, double r, double density,
           std::uint16_t mat, double pvx = 0, double pvy = 0, double pvz = 0,
           double pwx = 0, double pwy = 0, double pwz = 0);
  // Reorders every array: new index k holds old particle order[k].
  void permute(const std::vector<std::uint32_t>& order);
  void zero_forces();
  double solid_volume() const;
};

}  // namespace grainlab
