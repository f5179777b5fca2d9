// The experiment schema: the core layout of docs/experiment-graph.md plus, for every
// registered plugin, its parameter declaration (if plugin == name then params match it).
// Unknown keys are refused everywhere (additionalProperties: false).
#include "grainlab/experiment.hpp"
#include "grainlab/registry.hpp"
#include "core_layout.hpp"

namespace grainlab {
namespace {

json obj(json props, std::vector<std::string> required = {}) {
  json s = {{"type", "object"}, {"properties", std::move(props)}, {"additionalProperties", false}};
  if (!required.empty()) s["required"] = required;
  return s;
}
json num(std::string doc) { return {{"type", "number"}, {"description", std::move(doc)}}; }
json str(std::string doc) { return {{"type", "string"}, {"description", std::move(doc)}}; }
json vec3(std::string doc) {
  return {{"type", "array"}, {"items", {{"type", "number"}}}, {"minItems", 3}, {"maxItems", 3},
          {"description", std::move(doc)}};
}
json with_default(json s, json d) {
  s["default"] = std::move(d);
  return s;
}

const char* kFaces[] = {"x_lo", "x_hi", "y_lo", "y_hi", "z_lo", "z_hi"};

json walls_schema() {
  json cuboid = obj({{"lo", vec3("lower corner (m)")},
                     {"hi", vec3("upper corner (m)")},
                     {"material", str("material of the six walls")},
                     {"omit", {{"type", "array"}, {"items", {{"enum", kFaces}}}, {"uniqueItems", true},
                               {"description", "faces without a wall"}}}},
                    {"lo", "hi", "material"});
  json plane = obj({{"name", str("wall name")},
                    {"point", vec3("a point of the plane (m)")},
                    {"normal", vec3("normal, pointing into the domain")},
                    {"material", str("material name")},
                    {"velocity", vec3("prescribed velocity of the point (m/s): the normal part moves the "
                                      "plane, the in-plane part is a conveyor's surface speed")},
                    {"angular_velocity", vec3("prescribed angular velocity (rad/s) of the plane about its "
                                              "point; the normal turns, the surface moves at "
                                              "velocity + angular_velocity x (x - point)")}},
                   {"name", "point", "normal", "material"});
  return obj({{"cuboid", cuboid}, {"planes", {{"type", "array"}, {"items", plane}}}});
}

json dem_schema() {
  json dt = num("time step (s); omit it for dt_fraction x the critical time step");
  dt["exclusiveMinimum"] = 0;
  json props = {{"dt", dt}};
  for (auto& d : dem_defaults()) {
    json s = {{"description", d.doc}, {"default", d.value}};
    if (d.value.is_boolean()) s["type"] = "boolean";
    else if (d.value.is_number_integer()) s["type"] = "integer", s["minimum"] = 0;
    else s["type"] = "number", s["minimum"] = 0;
    props[d.key] = s;
  }
  for (const char* k : {"dt_safety", "dt_fraction"}) {
    props[k]["exclusiveMinimum"] = 0;
    props[k].erase("minimum");
  }
  props["max_overlap_fraction"]["exclusiveMinimum"] = 0;
  props["max_overlap_fraction"].erase("minimum");
  return obj(props, {});
}

json condition_schema() {
  // Exactly one kind; the readable message for a wrong mix comes from the validator.
  json cond = obj({{"steps", {{"type", "integer"}, {"minimum", 0}, {"description", "stage steps"}}},
                   {"time", {{"type", "number"}, {"minimum", 0}, {"description", "stage time (s)"}}},
                   {"metric", str("name of a published metric")},
                   {"above", num("ends when the metric is >= this")},
                   {"below", num("ends when the metric is <= this")},
                   {"min_steps", {{"type", "integer"}, {"minimum", 0},
                                  {"description", "the metric is not checked before this many stage steps"}}},
                   {"any", {{"type", "array"}, {"items", {{"$ref", "#/definitions/condition"}}}, {"minItems", 1}}},
                   {"all", {{"type", "array"}, {"items", {{"$ref", "#/definitions/condition"}}}, {"minItems", 1}}}});
  json kinds = json::array();
  for (auto k : {"steps", "time", "metric", "any", "all"}) kinds.push_back({{"required", {k}}});
  cond["oneOf"] = kinds;
  cond["dependencies"] = {{"metric", {{"oneOf", {{{"required", {"above"}}}, {{"required", {"below"}}}}}}},
                          {"above", {"metric"}},
                          {"below", {"metric"}},
                          {"min_steps", {"metric"}}};
  return cond;
}

json component_schema(const Registry& reg) {
  json names = json::array();
  for (auto* p : reg.all()) names.push_back(p->info.name);
  json every = obj({{"steps", {{"type", "integer"}, {"minimum", 1}}},
                    {"time", {{"type", "number"}, {"exclusiveMinimum", 0}}},
                    {"metric", str("metric whose change triggers an observation")},
                    {"delta", {{"type", "number"}, {"exclusiveMinimum", 0}}}});
  every["oneOf"] = {{{"required", {"steps"}}}, {{"required", {"time"}}}, {{"required", {"metric", "delta"}}}};
  every["dependencies"] = {{"metric", {"delta"}}, {"delta", {"metric"}}};
  json c = obj({{"id", {{"type", "string"}, {"minLength", 1}, {"description", "unique id"}}},
                {"plugin", {{"type", "string"}, {"enum", names}, {"description", "category/name"}}},
                {"params", with_default({{"type", "object"}}, json::object())},
                {"uses", {{"type", "object"}, {"additionalProperties", {{"type", "string"}}},
                          {"description", "role -> id of another component"}}},
                {"every", every}},
               {"id", "plugin"});
  json per_plugin = json::array();
  for (auto* p : reg.all())
    per_plugin.push_back({{"if", {{"properties", {{"plugin", {{"const", p->info.name}}}}}, {"required", {"plugin"}}}},
                          {"then", {{"properties", {{"params", params_schema(p->info.params)}}}}}});
  if (!per_plugin.empty()) c["allOf"] = per_plugin;
  return c;
}

// A material's properties: the ones the shipped contact models and generators read, with
// their physical ranges (so validate refuses what run would), and any other number a
// plugin may read.
json material_properties() {
  auto range = [](std::string doc, json bounds) {
    json s = {{"type", "number"}, {"description", std::move(doc)}};
    s.update(bounds);
    return s;
  };
  json props = {
      {"E", range("Young's modulus, Pa", {{"exclusiveMinimum", 0}})},
      {"nu", range("Poisson's ratio", {{"exclusiveMinimum", -1}, {"exclusiveMaximum", 0.5}})},
      {"density", range("grain density, kg/m^3", {{"exclusiveMinimum", 0}})},
      {"restitution", range("coefficient of restitution (0: perfectly plastic, the damping's limit)",
                            {{"minimum", 0}, {"maximum", 1}})},
      {"mu_s", range("sliding friction coefficient", {{"minimum", 0}})},
      {"mu_r", range("rolling friction coefficient", {{"minimum", 0}})},
      {"eta_r", range("rolling damping ratio", {{"minimum", 0}})},
      {"beta_r", range("rolling stiffness coefficient", {{"minimum", 0}})},
      {"rigid", {{"type", "boolean"},
                 {"description", "infinitely stiff (walls only; no E, nu): the pair's E*, G* are the grain's alone"}}}};
  return {{"type", "object"}, {"properties", props}, {"additionalProperties", {{"type", "number"}}},
          {"description", "property -> value (E, nu, density, restitution, mu_s, ...)"}};
}

// /material_pairs: coefficients of one pair of materials, replacing the geometric mean of
// the two materials' values the contact models would otherwise use.
json material_pairs_schema() {
  json pair = material_properties();
  for (const char* own : {"E", "nu", "density", "rigid"}) pair["properties"].erase(own);
  pair["properties"]["materials"] = {{"type", "array"}, {"items", {{"type", "string"}}}, {"minItems", 2},
                                     {"maxItems", 2}, {"description", "the two materials (either order; may be equal)"}};
  pair["required"] = {"materials"};
  pair["description"] = "pair coefficients (restitution, mu_s, mu_r, eta_r, beta_r, ...) for two materials";
  return {{"type", "array"}, {"items", pair}};
}

json stage_schema() {
  json props_override = {{"type", "object"},
                         {"additionalProperties", material_properties()},
                         {"description", "material -> property -> value during this stage"}};
  return obj({{"name", {{"type", "string"}, {"pattern", "^[A-Za-z0-9_][A-Za-z0-9_.-]{0,63}$"},
                        {"description", "stage name, also in checkpoint file names: letters, digits, _ . - "
                                        "(not first: . or -), at most 64"}}},
              {"components", {{"type", "array"}, {"items", {{"type", "string"}}}, {"uniqueItems", true},
                              {"description", "ids of the components active in this stage"}}},
              {"until", {{"$ref", "#/definitions/condition"}}},
              {"max_steps", {{"type", "integer"}, {"minimum", 1}}},
              {"on_max_steps", with_default({{"enum", {"fail", "continue"}}}, "fail")},
              {"materials", props_override}},
             {"name", "components", "until"});
}

// The sweep block (docs/sweeps.md): the validator checks labels, ids and pointers.
json sweep_schema() {
  json axis = obj({{"name", {{"type", "string"}, {"minLength", 1}, {"description", "axis name, used in variant labels"}}},
                   {"pointer", str("a JSON pointer into the document (its parent must exist), set like --set")},
                   {"component", str("a component id: with param, the value goes to params[param]; without, "
                                     "the value {plugin, params, uses, every} replaces the component's plugin and params")},
                   {"param", str("a parameter of the component")},
                   {"values", {{"type", "array"}, {"minItems", 1}, {"description", "one per variant along this axis"}}},
                   {"labels", {{"type", "array"}, {"items", {{"type", "string"}, {"minLength", 1}}}, {"uniqueItems", true},
                               {"description", "one per value; default: plugin name after '/', number text, string, "
                                               "arrays joined with x"}}}},
                  {"name", "values"});
  axis["oneOf"] = {{{"required", {"pointer"}}}, {{"required", {"component"}}}};
  axis["dependencies"] = {{"param", {"component"}}};
  json slurm = obj({{"partition", str("sbatch --partition")},
                    {"time", str("sbatch --time, e.g. 00:30:00")},
                    {"cpus_per_task", {{"type", "integer"}, {"minimum", 1}, {"description", "sbatch --cpus-per-task; the run's threads"}}},
                    {"mem", str("sbatch --mem, e.g. 2G")},
                    {"extra", {{"type", "array"}, {"items", {{"type", "string"}}}, {"description", "more #SBATCH arguments"}}}});
  return obj({{"name", str("sweep name; default: the experiment name")},
              {"combine", with_default({{"enum", {"grid", "zip"}}, {"description", "grid: cartesian product; zip: axes of equal length taken together"}}, "grid")},
              {"axes", {{"type", "array"}, {"items", axis}, {"minItems", 1}}},
              {"reference", {{"type", "object"}, {"additionalProperties", {{"type", "string"}}},
                             {"description", "axis name -> value label of the variant the others are compared against"}}},
              {"shared_stages", {{"type", "integer"}, {"minimum", 0},
                                 {"description", "the first N stages run once, from the base document, and every "
                                                 "variant resumes from their checkpoint (docs/sweeps.md)"}}},
              {"jobs", {{"type", "integer"}, {"minimum", 1}, {"description", "local pool size"}}},
              {"threads", {{"type", "integer"}, {"minimum", 0}, {"description", "OpenMP threads per variant"}}},
              {"slurm", slurm}},
             {"axes"});
}

}  // namespace

json experiment_schema(const Registry& reg) {
  json material = material_properties();
  json outputs = obj({{"snapshots_every_steps", with_default({{"type", "integer"}, {"minimum", 0}}, 0)},
                      {"checkpoint", with_default({{"type", "boolean"}}, true)},
                      {"snapshot_wall_contacts",
                       {{"type", "boolean"},
                        {"description", "snapshots also carry the particle-wall contacts (default false; "
                                        "docs/results.md)"}}},
                      {"flush_every_steps", {{"type", "integer"}, {"minimum", 1}}}});
  json top = obj({{"experiment", {{"type", "string"}, {"minLength", 1}, {"description", "name of the run"}}},
                  {"description", str("free text")},
                  {"materials", {{"type", "object"}, {"additionalProperties", material}, {"minProperties", 1}}},
                  {"material_pairs", material_pairs_schema()},
                  {"walls", walls_schema()},
                  {"gravity", with_default(vec3("m/s^2"), json::array({0, 0, 0}))},
                  {"dem", dem_schema()},
                  {"components", {{"type", "array"}, {"items", component_schema(reg)}}},
                  {"stages", {{"type", "array"}, {"items", stage_schema()}, {"minItems", 1}}},
                  {"outputs", with_default(outputs, json::object())},
                  {"sweep", sweep_schema()}},
                 {"experiment", "materials", "dem", "components", "stages"});
  json schema = {{"$schema", "http://json-schema.org/draft-07/schema#"},
                 {"title", "grainlab experiment graph"},
                 {"description", "Generated by `grainlab schema` from the core layout and the plugins' "
                                 "parameter declarations; see docs/experiment-graph.md."},
                 {"definitions", {{"condition", condition_schema()}}}};
  schema.update(top);
  return schema;
}

}  // namespace grainlab
