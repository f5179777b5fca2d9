#pragma once
// A stage's `until`: steps, stage time, a metric crossing a value, or any/all of those.
#include <functional>
#include <string>

#include "grainlab/params.hpp"
#include "grainlab/state.hpp"

namespace grainlab::detail {

struct EndCondition {
  std::function<bool(const SimState&, double stage_time)> done;
  // Fraction of the way to the end in [0, 1] (for progress lines); < 0 when unknown.
  std::function<double(const SimState&, double stage_time)> progress;
  std::string text;  // human-readable, for logs
};

// `pointer` is the JSON pointer of the `until` node (for error messages).
EndCondition parse_end_condition(const json& until, const std::string& pointer);

}  // namespace grainlab::detail
