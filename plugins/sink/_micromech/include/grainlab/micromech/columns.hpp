#pragma once
// Row columns for tensors: the sinks record principal values, the major and minor
// directions, and the six components under consistent names.
#include <string>
#include <utility>
#include <vector>

#include "grainlab/micromech/tensors.hpp"

namespace grainlab::micromech {

using Columns = std::vector<std::pair<std::string, double>>;

// <name>_1, <name>_2, <name>_3 (descending).
void add_principal_values(Columns& c, const std::string& name, const Principal& p);
// <name>_v1_x.._z (direction of the largest value), <name>_v3_x.._z (smallest).
void add_principal_directions(Columns& c, const std::string& name, const Principal& p);
// <name>_xx, _yy, _zz, _xy, _xz, _yz of the symmetric part.
void add_components(Columns& c, const std::string& name, const Mat3& m);

}  // namespace grainlab::micromech
