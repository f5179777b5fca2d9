#pragma once
// Spheres as flat arrays (structure of arrays): the hot loops stream these.
#include <cstdint>
#include <deque>
#include <string>
#include <vector>

namespace grainlab {

// A per-particle quantity a component owns (the fluid's force on each grain, a tracer...):
// columns that follow the particles through every reorder (spatial sorts), resize and
// checkpoint (saved as binary). Components look a field up by name.
struct ParticleField {
  std::string name;
  std::vector<std::vector<double>> columns;  // one per component, each size() long
};

// Fields the engine itself reads: added to every force pass when present, so a force set
// at a coupling step acts on every step until the next one.
inline constexpr const char* kExternalForce = "external_force";    // N, 3 components
inline constexpr const char* kExternalTorque = "external_torque";  // N m, 3 components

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
  std::deque<ParticleField> fields;  // deque: a field's address survives adding others

  // The field `name` with `components` columns, created zero-filled if absent; an existing
  // field with another component count is an error (two owners disagreeing).
  ParticleField& field(const std::string& name, std::size_t components);
  ParticleField* find_field(const std::string& name);
  const ParticleField* find_field(const std::string& name) const;

  std::size_t size() const { return id.size(); }
  void resize(std::size_t n);
  void reserve(std::size_t n);  // room for n particles: add() then does not reallocate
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
