// generator/random_loose: a loose random packing of non-overlapping spheres in a box, with
// diameters drawn from a particle size distribution (percent passing by mass).
// Random sequential addition, largest first, on a hash grid: reaches solid fractions of
// about 0.3-0.35 before it jams, which is what a loose start for consolidation needs.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <unordered_map>

#include "grainlab/errors.hpp"
#include "grainlab/generator/box.hpp"
#include "grainlab/plugin.hpp"
#include "psd.hpp"

namespace {

using namespace grainlab;

class RandomLoose : public Generator {
 public:
  void setup(Setup& s) override {
    ptr_ = s.params.pointer();
    count_ = s.params.integer("count");
    seed_ = static_cast<std::uint64_t>(s.params.integer("seed"));
    material_ = s.params.str("material");
    attempts_ = s.params.integer("attempts_per_particle");
    if (s.params.has("psd_table") && !s.params.nums("psd_table").empty()) {
      const auto flat = s.params.nums("psd_table");
      if (flat.size() % 2)
        throw InputError(ptr_ + "/psd_table: give pairs [d1, p1, d2, p2, ...] (diameter m, percent passing)");
      for (std::size_t k = 0; k < flat.size(); k += 2) {
        table_.d.push_back(flat[k]);
        table_.passing.push_back(flat[k + 1]);
      }
    } else {
      table_from_builtin_ = true;
      try {
        table_ = psd::builtin(s.params.str("psd"));
      } catch (const std::invalid_argument& e) {
        throw InputError(ptr_ + "/psd: " + e.what());
      }
    }
    if (auto err = psd::check(table_); !err.empty())
      throw InputError(ptr_ + (!table_from_builtin_ ? "/psd_table: " : "/psd: ") + err);
    scale_ = s.params.num("scale");
    box_.read(s.params, ptr_);
  }

  void generate(SimState& s) override {
    const auto [mat, rho] = generator::grain_material(s, material_, ptr_);
    const auto [lo, hi] = box_.corners(s, ptr_);
    psd::Sampler sampler(table_);
    std::mt19937_64 rng(seed_);
    std::vector<double> radii(static_cast<std::size_t>(count_));
    for (double& r : radii) r = 0.5 * scale_ * sampler.draw(rng);
    std::sort(radii.begin(), radii.end(), std::greater<>());
    const double rmax = radii.front();
    double vs = 0;
    for (double r : radii) vs += 4.0 / 3.0 * std::numbers::pi * r * r * r;
    const double vbox = (hi[0] - lo[0]) * (hi[1] - lo[1]) * (hi[2] - lo[2]);
    if (vs > 0.45 * vbox)
      throw InputError(ptr_ + "/count: " + std::to_string(count_) + " particles fill " +
                       std::to_string(vs / vbox) + " of the box; random placement jams above "
                       "about 0.35: enlarge the box or lower the count");

    const double cell = 2 * rmax;
    auto key = [&](long i, long j, long k) { return (i * 73856093L) ^ (j * 19349663L) ^ (k * 83492791L); };
    std::unordered_multimap<long, std::size_t> grid;
    std::vector<std::array<double, 3>> pos;
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const std::int64_t base_id = static_cast<std::int64_t>(s.particles.size()) + 1;
    for (std::size_t q = 0; q < radii.size(); ++q) {
      const double r = radii[q];
      bool placed = false;
      for (long t = 0; t < attempts_ && !placed; ++t) {
        std::array<double, 3> p;
        for (int a = 0; a < 3; ++a) p[a] = lo[a] + r + u(rng) * (hi[a] - lo[a] - 2 * r);
        const long ci = long(std::floor(p[0] / cell)), cj = long(std::floor(p[1] / cell)),
                   ck = long(std::floor(p[2] / cell));
        bool free = true;
        for (long di = -1; di <= 1 && free; ++di)
          for (long dj = -1; dj <= 1 && free; ++dj)
            for (long dk = -1; dk <= 1 && free; ++dk) {
              auto range = grid.equal_range(key(ci + di, cj + dj, ck + dk));
              for (auto it = range.first; it != range.second; ++it) {
                const auto& o = pos[it->second];
                const double rr = radii[it->second] + r;
                const double dx = o[0] - p[0], dy = o[1] - p[1], dz = o[2] - p[2];
                if (dx * dx + dy * dy + dz * dz < rr * rr) { free = false; break; }
              }
            }
        if (!free) continue;
        grid.emplace(key(ci, cj, ck), pos.size());
        pos.push_back(p);
        placed = true;
      }
      if (!placed)
        throw RunError(ptr_ + ": could not place particle " + std::to_string(q + 1) + " of " +
                       std::to_string(count_) + " after " + std::to_string(attempts_) +
                       " attempts; enlarge the box or lower the count");
    }
    for (std::size_t q = 0; q < pos.size(); ++q)
      s.particles.add(base_id + static_cast<std::int64_t>(q), pos[q][0], pos[q][1], pos[q][2],
                      radii[q], rho, mat);
  }

 private:
  std::string ptr_, material_;
  long long count_ = 0, attempts_ = 0;
  std::uint64_t seed_ = 0;
  double scale_ = 1;
  psd::Table table_;
  generator::Box box_;  // lo/hi, else the cell
  bool table_from_builtin_ = false;
};

PluginInfo info() {
  return make_plugin<RandomLoose>(
      "generator/random_loose", "1.0",
      "Loose random non-overlapping spheres in a box, diameters from a PSD table (percent "
      "passing by mass). Built-in PSDs: nevada_sand_x10 (0.75-2.5 mm), uniform_1mm.",
      {P("count", ParamType::Integer, "1", "number of particles (at most 1e8; a run holds about 0.4 kB per particle and 0.3 kB per Verlet candidate pair, docs/performance.md)").min(1).max(1e8),
       P("psd", ParamType::String, "", "built-in particle size distribution").def("nevada_sand_x10")
           .choices({"nevada_sand_x10", "uniform_1mm"}),
       P("psd_table", ParamType::NumberArray, "m, %",
         "own PSD as flat pairs [d1, p1, d2, p2, ...] (diameter, percent passing); overrides psd").def(json::array()),
       P("scale", ParamType::Number, "1", "factor on every diameter").def(1.0).min(0, true),
       P("material", ParamType::String, "", "material of the particles").def("sand"),
       P("seed", ParamType::Integer, "1", "random seed").def(1).min(0),
       P("attempts_per_particle", ParamType::Integer, "1", "placement tries before giving up").def(20000).min(1),
       P("lo", ParamType::NumberArray, "m", "box lower corner (default: the cuboid cell)").def(json::array()),
       P("hi", ParamType::NumberArray, "m", "box upper corner (default: the cuboid cell)").def(json::array())});
}

}  // namespace

GRAINLAB_PLUGIN(info)
