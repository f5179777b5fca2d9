#pragma once
// A stage's `until`: steps, stage time, a metric crossing a value, or any/all of those.
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "grainlab/params.hpp"
#include "grainlab/state.hpp"

namespace grainlab::detail {

struct EndCondition {
  std::function<bool(const SimState&, double stage_time)> done;
  // Fraction of the way to the end in [0, 1] (for progress lines); < 0 when unknown.
  std::function<double(const SimState&, double stage_time)> progress;
  std::string text;  // human-readable, for logs
  // The metrics it reads, with the pointer of each condition (a misspelled name never
  // fires: the scheduler checks they are published), and whether it ends by itself in a
  // finite number of steps (steps or time; any: one part; all: every part).
  std::vector<std::pair<std::string, std::string>> metrics;
  bool bounded = false;
};

// `pointer` is the JSON pointer of the `until` node (for error messages).
EndCondition parse_end_condition(const json& until, const std::string& pointer);

}  // namespace grainlab::detail
