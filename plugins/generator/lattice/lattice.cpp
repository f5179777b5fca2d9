// generator/lattice: equal spheres on a simple cubic or face-centred cubic lattice, centred
// in the cuboid cell (or in a box given as lo and hi). `count` is the number of cubic unit
// cells along x, y and z: a simple cubic cell holds 1 sphere, an fcc cell 4, so the lattice
// has count_x count_y count_z (x 4) spheres. `spacing` is the nearest-neighbour centre
// distance in diameters: below 1 every neighbour pair overlaps by (1 - spacing) d (6
// contacts per interior sphere in simple cubic, 12 in fcc), above 1 none touches. A
// deterministic jitter (seeded) displaces each centre by up to jitter x d along every axis.
#include <array>
#include <cmath>
#include <random>
#include <string>

#include "grainlab/errors.hpp"
#include "grainlab/generator/box.hpp"
#include "grainlab/plugin.hpp"

namespace {

using namespace grainlab;

class Lattice : public Generator {
 public:
  void setup(Setup& s) override {
    ptr_ = s.params.pointer();
    fcc_ = s.params.str("packing") == "fcc";
    const auto n = s.params.nums("count");
    for (int a = 0; a < 3; ++a) {
      // the schema bounds each element (integer >= 1); this guards direct use
      if (!(n[a] >= 1) || n[a] != std::floor(n[a]))
        throw InputError(ptr_ + "/count: element " + std::to_string(a) + " must be an integer >= 1");
      count_[a] = static_cast<long long>(n[a]);
    }
    const long long total = count_[0] * count_[1] * count_[2] * (fcc_ ? 4 : 1);
    if (total > 100000000LL)
      throw InputError(ptr_ + "/count: " + std::to_string(total) +
                       " particles; at most 1e8 (a run holds about 0.4 kB per particle and 0.3 kB per Verlet candidate "
                       "pair, docs/performance.md)");
    diameter_ = s.params.num("diameter");
    spacing_ = s.params.num("spacing");
    jitter_ = s.params.num("jitter");
    seed_ = static_cast<std::uint64_t>(s.params.integer("seed"));
    material_ = s.params.str("material");
    box_.read(s.params, ptr_);
  }

  void generate(SimState& s) override {
    const auto [mat, rho] = generator::grain_material(s, material_, ptr_);
    const auto [lo, hi] = box_.corners(s, ptr_);
    const double d = diameter_, r = 0.5 * d;
    // cubic lattice constant: the nearest neighbours sit at a (sc) or a / sqrt(2) (fcc)
    const double a_lat = spacing_ * d * (fcc_ ? std::sqrt(2.0) : 1.0);
    const double reach = jitter_ * d;  // largest displacement along an axis
    std::array<double, 3> origin{};
    for (int a = 0; a < 3; ++a) {
      const double span = (static_cast<double>(count_[a]) - (fcc_ ? 0.5 : 1.0)) * a_lat;
      const double need = span + d + 2 * reach;
      const double room = hi[a] - lo[a];
      if (need > room)
        throw InputError(ptr_ + "/count: the lattice needs " + std::to_string(need) + " m along " +
                         std::string(1, "xyz"[a]) + " but the box is " + std::to_string(room) +
                         " m; lower count, diameter or spacing, or enlarge the cell");
      origin[a] = lo[a] + 0.5 * (room - span);  // centred
    }
    static constexpr double kBasisFcc[4][3] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
    static constexpr double kBasisSc[1][3] = {{0, 0, 0}};
    const int nb = fcc_ ? 4 : 1;
    const auto& basis = fcc_ ? kBasisFcc : kBasisSc;
    std::mt19937_64 rng(seed_);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::int64_t id = static_cast<std::int64_t>(s.particles.size()) + 1;
    // z slowest, x fastest: neighbouring ids are neighbours in space
    for (long long k = 0; k < count_[2]; ++k)
      for (long long j = 0; j < count_[1]; ++j)
        for (long long i = 0; i < count_[0]; ++i)
          for (int b = 0; b < nb; ++b) {
            std::array<double, 3> p{origin[0] + (static_cast<double>(i) + basis[b][0]) * a_lat,
                                    origin[1] + (static_cast<double>(j) + basis[b][1]) * a_lat,
                                    origin[2] + (static_cast<double>(k) + basis[b][2]) * a_lat};
            if (reach > 0)
              for (double& c : p) c += reach * u(rng);
            s.particles.add(id++, p[0], p[1], p[2], r, rho, mat);
          }
  }

 private:
  std::string ptr_, material_;
  bool fcc_ = true;
  std::array<long long, 3> count_{};
  double diameter_ = 0, spacing_ = 1, jitter_ = 0;
  std::uint64_t seed_ = 1;
  generator::Box box_;  // lo/hi, else the cell
};

PluginInfo info() {
  return make_plugin<Lattice>(
      "generator/lattice", "1.0",
      "Equal spheres on a simple cubic or fcc lattice, centred in the cuboid cell (or in lo..hi). "
      "count: cubic unit cells along x, y, z (1 sphere each in simple_cubic, 4 in fcc). spacing: "
      "nearest-neighbour centre distance in diameters (0.999: every neighbour a contact, 1.05: "
      "none). Optional seeded jitter. For scaling and memory tests (apps/bench/memory.sh).",
      {P("packing", ParamType::String, "", "lattice").def("fcc").choices({"simple_cubic", "fcc"}),
       P("count", ParamType::IntegerArray, "1",
         "cubic unit cells along x, y, z; particles = their product (x 4 for fcc), at most 1e8")
           .size(3).min(1).max(1e6),
       P("diameter", ParamType::Number, "m", "sphere diameter").min(0, true),
       P("spacing", ParamType::Number, "1",
         "nearest-neighbour centre distance / diameter (< 1: neighbours overlap)")
           .def(1.0).min(0.9).max(10),
       P("jitter", ParamType::Number, "1",
         "largest random displacement of a centre along each axis / diameter").def(0.0).min(0).max(0.5),
       P("seed", ParamType::Integer, "1", "random seed of the jitter").def(1).min(0),
       P("material", ParamType::String, "", "material of the particles").def("sand"),
       P("lo", ParamType::NumberArray, "m", "box lower corner (default: the cuboid cell)").def(json::array()),
       P("hi", ParamType::NumberArray, "m", "box upper corner (default: the cuboid cell)").def(json::array())});
}

}  // namespace

GRAINLAB_PLUGIN(info)
