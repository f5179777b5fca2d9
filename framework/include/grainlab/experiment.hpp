#pragma once
// The experiment graph: one document model (nlohmann::json), two syntaxes (JSON, XML).
// Layout: docs/experiment-graph.md. Schema: schemas/experiment.schema.json.
#include <string>
#include <vector>

#include "grainlab/params.hpp"

namespace grainlab {

class Registry;

// Reads a .json or .xml file into the document model; InputError names the file and line.
json load_document(const std::string& path);
// A document's text, read as load_document reads the file `source_name` (JSON, or XML when
// the name ends in .xml): the readers without the file, e.g. for the fuzz targets.
json parse_document(const std::string& text, const std::string& source_name);
json xml_to_json(const std::string& xml_text, const std::string& source_name = "<xml>");
std::string json_to_xml(const json& doc);
std::string to_json_text(const json& doc);

// Applies "--set /pointer=value": value parsed as JSON when it is valid JSON, else taken as
// a string. The parent of the pointer must exist. InputError names the pointer.
void apply_override(json& doc, const std::string& assignment);
// The document from its file with the overrides applied in order; the overrides' problems
// are collected (not the first thrown) and returned through `errors`.
json load_with_overrides(const std::string& path, const std::vector<std::string>& overrides,
                         std::vector<std::string>& errors);

// The schema: the core layout plus, for each plugin, its parameter declaration.
json experiment_schema(const Registry& reg);

// Validates against the schema and every plugin's declaration, fills defaults in place, and
// checks references (stage components, "uses" ids, materials). Returns all problems, each
// "<json pointer>: <message>"; empty when the document is good.
std::vector<std::string> validate_experiment(json& doc, const Registry& reg);

// load + overrides + validate; throws InputError with every message.
json resolve_experiment(const std::string& path, const std::vector<std::string>& overrides,
                        const Registry& reg);

}  // namespace grainlab
