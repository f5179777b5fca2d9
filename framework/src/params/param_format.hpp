#pragma once
// Small text helpers shared by the parameter checks and the experiment validator, so every
// message shows values the same way.
#include <string>
#include <vector>

#include "grainlab/params.hpp"

namespace grainlab {

// Shortest readable form of a number: 0.6, 1e-05, 160000.
std::string fmt_num(double x);
// "a string \"abc\"", "a number 3", "an object", ... for "got ..." in messages.
std::string describe(const json& v);
// "a, b, c"
std::string join_list(const std::vector<std::string>& items);
// "Pa" or "dimensionless"
std::string unit_text(const ParamDecl& d);
bool integral(double x);

}  // namespace grainlab
