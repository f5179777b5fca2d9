#pragma once
// Defaults of the core layout that the loader fills (and records), shared by the schema
// generator and the validator so both say the same thing.
#include <string>
#include <vector>

#include "grainlab/params.hpp"

namespace grainlab {

struct CoreDefault {
  std::string key;
  json value;
  std::string doc;
};

// The `dem` block's optional keys (docs/experiment-graph.md).
const std::vector<CoreDefault>& dem_defaults();

}  // namespace grainlab
