#pragma once
// The simulation state every component sees: particles, walls, materials, the last contact
// batches, clocks, and the named scalar metrics that end conditions and sinks read.
#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "grainlab/contact_batch.hpp"
#include "grainlab/metrics.hpp"
#include "grainlab/params.hpp"
#include "grainlab/particles.hpp"
#include "grainlab/walls.hpp"

namespace grainlab {

// Coefficients given for one pair of materials (/material_pairs/k): they replace the pair
// value a contact model would otherwise form from both materials (the geometric mean).
struct MaterialPair {
  std::size_t a = 0, b = 0;  // material indices (unordered: (a, b) is (b, a))
  json props;                // coefficient -> value (restitution, mu_s, mu_r, ...)
  std::string pointer;       // "/material_pairs/<k>", for messages
};

// Named materials with their properties (E, nu, density, restitution, mu_s, ...), as given
// in the graph; contact plugins read the keys they declare. A material with "rigid": true
// is infinitely stiff (walls only: it adds nothing to the pair's 1/E* and 1/G*).
struct Materials {
  std::vector<std::string> names;
  std::vector<json> props;
  std::vector<MaterialPair> pairs;
  std::size_t size() const { return names.size(); }
  bool rigid(std::size_t m) const;
  // The /material_pairs entry of materials a and b (either order) that sets `key`, or null.
  const MaterialPair* pair_setting(std::size_t a, std::size_t b, const std::string& key) const;
  int index(const std::string& name) const;  // -1 if absent
  // Property `key` of material m; throws InputError naming /materials/<name>/<key>.
  double get(std::size_t m, const std::string& key) const;
  double get_or(std::size_t m, const std::string& key, double fallback) const;
};

// A source of pore pressure (a fluid component). u is the excess pore pressure, compression
// positive, as the walls of a sealed cell feel it.
class PorePressureSource {
 public:
  virtual ~PorePressureSource() = default;
  virtual double pore_pressure() const = 0;
  // The excess pore pressure on wall `k` of the scene's wall list: the area-weighted mean of
  // the boundary cells' pressure on that wall's face (a field solver, a seepage flow); a
  // uniform source is the special case where every wall feels pore_pressure().
  virtual double wall_pore_pressure(std::size_t k) const {
    (void)k;
    return pore_pressure();
  }
  // How u answers a change of the cell's volume, for the stress servos' gains (a servo that
  // ignores it over-corrects by the fluid's share of the stiffness and oscillates):
  //   du = volumetric_stiffness() * d eps_v,   eps_v = -dV / V (compression positive),
  // the grains incompressible. 0: u does not follow the volume (drained, a fixed u); a field
  // solver reports its lumped equivalent; +inf: the fluid keeps the cell's volume constant
  // (a constant-volume test), and u is the reaction of that constraint, which the servo that
  // enforces it reports through set_reaction().
  virtual double volumetric_stiffness() const { return 0.0; }
  virtual void set_reaction(double u) { (void)u; }
};

struct SimState {
  Particles particles;
  Walls walls;
  Materials materials;
  std::array<double, 3> gravity{0, 0, 0};

  double time = 0;
  double dt = 0;
  std::int64_t step = 0;          // steps since the run began
  std::int64_t stage_step = 0;    // steps since the current stage began
  std::string stage;
  double skin = 0;                // neighbour skin

  // Last step's contact batches (read-only to sinks).
  ContactBatch pp;  // particle-particle
  ContactBatch pw;  // particle-wall

  // Current pore pressure (nullptr: dry/drained, u = 0).
  PorePressureSource* fluid = nullptr;

  // Named scalars published by components ("axial_strain", "p_eff", "I_uf", ...).
  Metrics metrics;

  double pore_pressure() const { return fluid ? fluid->pore_pressure() : 0.0; }
  double wall_pore_pressure(std::size_t k) const { return fluid ? fluid->wall_pore_pressure(k) : 0.0; }
  // An axis's pore pressure as its walls feel it: the mean of the cell's two walls on it
  // (as Walls::contact_stress averages their contact forces); the uniform u without a cell.
  double axis_pore_pressure(int axis) const {
    if (!fluid) return 0.0;
    if (!walls.cell.present) return fluid->pore_pressure();
    const int lo = walls.cell.index[axis][0], hi = walls.cell.index[axis][1];
    if (lo < 0 || hi < 0) return fluid->pore_pressure();
    return 0.5 * (fluid->wall_pore_pressure(std::size_t(lo)) + fluid->wall_pore_pressure(std::size_t(hi)));
  }
  double metric(const std::string& k, double fallback = 0) const {
    auto it = metrics.find(k);
    return it == metrics.end() ? fallback : it->second;
  }
};

// How servos and macro measures read the cell's stress: walls carry contact (effective)
// stress only; the pore pressure the axis's walls feel is added to get the total stress a
// cell pressure acts on. A servo written against total() works unchanged when a fluid
// component appears, uniform (lumped) or a field with a pressure per wall.
class StressReader {
 public:
  explicit StressReader(const SimState& s) : s_(s) {}
  double effective(int axis) const { return s_.walls.contact_stress(axis); }
  double pore_pressure() const { return s_.pore_pressure(); }
  double pore_pressure(int axis) const { return s_.axis_pore_pressure(axis); }
  double total(int axis) const { return effective(axis) + pore_pressure(axis); }
  double volumetric_stiffness() const { return s_.fluid ? s_.fluid->volumetric_stiffness() : 0.0; }
 private:
  const SimState& s_;
};

}  // namespace grainlab
