#pragma once
// Small scenes for the engine and scheduler tests, with the real plugins from the build.
#include <map>
#include <memory>
#include <string>
#include <random>
#include <vector>

#include "grainlab/dem_engine.hpp"
#include "grainlab/registry.hpp"

namespace grainlab::test {

Registry& registry();  // the build tree's plugins

// A material table with the bench's sand (E low so dt can be large).
void add_sand(SimState& s, double E = 1e7, double mu_s = 0.5);
// n random non-overlapping spheres (radius r0 +- 20 %) in [0, L]^3, random velocities.
void random_cloud(SimState& s, int n, double L, double r0, double vmax, std::uint64_t seed);
// Six walls of the cube [0, L]^3.
void cube_walls(SimState& s, double L);

struct Models {
  std::unique_ptr<Component> hertz, rolling;
  std::vector<ContactModel*> list() const;
};
Models make_models(SimState& s, bool rolling);

// A plugin instance set up as the scheduler's loader would: `params` validated with the
// defaults filled (an InputError on bad ones), `uses` as its "uses" map, at /components/0.
std::unique_ptr<Component> make_component(const std::string& plugin, json params, SimState& s,
                                          std::map<std::string, Component*> uses = {});

// Validates (an InputError listing the errors otherwise) and runs an experiment quietly
// into `out`, resuming from `resume` when given, with mid-stage checkpoints at those steps.
void run_into(json doc, const std::string& out, const std::string& resume = "",
              std::vector<std::int64_t> checkpoint_at = {});
// Validates (expecting no errors) and runs an experiment quietly into a fresh temporary
// folder named after `tag`; returns the folder.
std::string run_quietly(json doc, const std::string& tag);
// Volume of the cuboid cell stored in a checkpoint (walls x_lo, x_hi, y_lo, y_hi, z_lo, z_hi).
double checkpoint_cell_volume(const json& checkpoint);

}  // namespace grainlab::test
