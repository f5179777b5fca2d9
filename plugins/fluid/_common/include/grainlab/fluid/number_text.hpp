#pragma once
// The field solvers' name for the framework's shortest round-trip formatter.
#include "grainlab/number_text.hpp"

namespace grainlab::fluid {

inline std::string number(double v) { return number_text(v); }

}  // namespace grainlab::fluid
