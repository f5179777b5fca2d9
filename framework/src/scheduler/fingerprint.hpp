#pragma once
// The physics fingerprint of a checkpoint: the parts of the resolved experiment that made
// the state it holds (materials, dem, walls, gravity, the components the stages so far used,
// those stages). A resume compares it with the experiment given now, so a changed contact
// model, dt or material is refused by name instead of silently continuing another physics.
#include <functional>
#include <string>
#include <vector>

#include "grainlab/params.hpp"

namespace grainlab::detail {

// Canonical resolved JSON (not a hash: the differences must be named). Stages before
// `next_stage` count in full; with `mid_stage`, stage `next_stage` too, less its end
// condition (until, max_steps, on_max_steps: extending a stage is no change of physics).
// Sinks only observe, so they are left out, with every later stage and the outputs.
json physics_fingerprint(const json& doc, std::size_t next_stage, bool mid_stage,
                         const std::function<bool(const std::string& plugin)>& is_sink);

struct Change {
  std::string pointer;  // in the document given now ("/dem/dt", "/components/2/plugin")
  std::string then, now;  // the values as text; "absent" where there is none
};

// Leaf by leaf; components are matched by id and named by their index in `now_doc`.
std::vector<Change> fingerprint_changes(const json& then, const json& now, const json& now_doc);

// True when `pointer` is one of `allowed` or lies below one of them.
bool change_allowed(const std::string& pointer, const std::vector<std::string>& allowed);

}  // namespace grainlab::detail
