#pragma once
// `grainlab plugins` listings: JSON (for tools) and Markdown (docs/plugins.md).
#include <string>

#include <grainlab/registry.hpp>

namespace grainlab::cli {

// [{name, category, version, library, doc, params: [{name, type, unit, default, min, max,
//   exclusive_min, choices, size, doc}]}], sorted by name.
json plugins_json(const Registry& reg);
// Stable text (no library paths): the committed docs/plugins.md is this output.
std::string plugins_markdown(const Registry& reg);
// Plain text for a terminal.
std::string plugins_text(const Registry& reg);

}  // namespace grainlab::cli
