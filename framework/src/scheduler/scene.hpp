#pragma once
// Builds the framework-owned scene (materials, walls, gravity, time step) from the graph.
#include "grainlab/dem_engine.hpp"
#include "grainlab/params.hpp"
#include "grainlab/state.hpp"

namespace grainlab::detail {

void build_scene(const json& doc, SimState& s);
EngineOptions engine_options(const json& doc);
// Applies a stage's material overrides on top of the graph's materials.
// (and reads /material_pairs).
void apply_materials(const json& doc, const json* overrides, SimState& s);
void apply_material_pairs(const json& doc, SimState& s);
// InputError when a particle is made of a rigid material (walls only).
void refuse_rigid_grains(const SimState& s);

}  // namespace grainlab::detail
