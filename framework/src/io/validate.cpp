// Validation of an experiment document: the JSON schema (valijson) for the core layout,
// each plugin's declaration (validate_and_fill) for params, and the checks a schema cannot
// express (references between ids, materials, end conditions). Every message starts with
// the JSON pointer of the offending value.
#include <algorithm>
#include <map>
#include <set>
#include <valijson/adapters/nlohmann_json_adapter.hpp>
#include <valijson/schema.hpp>
#include <valijson/schema_parser.hpp>
#include <valijson/validation_results.hpp>
#include <valijson/validator.hpp>

#include "../params/param_format.hpp"
#include "core_layout.hpp"
#include "grainlab/errors.hpp"
#include "grainlab/experiment.hpp"
#include "grainlab/registry.hpp"

namespace grainlab {

const std::vector<CoreDefault>& dem_defaults() {
  static const std::vector<CoreDefault> d = {
      {"skin", 0.0, "neighbour-list skin (m); 0: 0.1 x the smallest particle diameter"},
      {"dt_fraction", 0.2, "without dt: the time step is this fraction of the smallest critical "
                           "time step (Rayleigh, Hertz) of each stage's contact models"},
      {"dt_safety", 0.25, "fraction of the critical time step the time step may reach"},
      {"allow_unsafe_dt", false, "run even when dt exceeds dt_safety x the critical step"},
      {"max_overlap_fraction", 0.1, "largest overlap, as a fraction of the smaller radius, before the run stops"},
      {"sort_every", 10, "neighbour rebuilds between spatial sorts (0 = never)"},
  };
  return d;
}

namespace {

struct Problem {
  std::string ptr, msg;
  bool generic = false;  // a schema wrapper with no more specific message below it
};

std::string esc(const std::string& key) {
  std::string s;
  for (char c : key) s += c == '~' ? "~0" : c == '/' ? "~1" : std::string(1, c);
  return s;
}

// ---- filling the core layout's defaults ----------------------------------------------
void fill_core_defaults(json& doc) {
  if (!doc.contains("gravity")) doc["gravity"] = {0, 0, 0};
  if (doc.contains("dem") && doc["dem"].is_object())
    for (auto& d : dem_defaults())
      if (!doc["dem"].contains(d.key)) doc["dem"][d.key] = d.value;
  if (!doc.contains("outputs")) doc["outputs"] = json::object();
  if (doc["outputs"].is_object()) {
    auto& o = doc["outputs"];
    if (!o.contains("snapshots_every_steps")) o["snapshots_every_steps"] = 0;
    if (!o.contains("checkpoint")) o["checkpoint"] = true;
  }
  if (doc.contains("components") && doc["components"].is_array())
    for (auto& c : doc["components"])
      if (c.is_object() && !c.contains("params")) c["params"] = json::object();
  if (doc.contains("stages") && doc["stages"].is_array())
    for (auto& s : doc["stages"])
      if (s.is_object() && !s.contains("on_max_steps")) s["on_max_steps"] = "fail";
}

// ---- checks the schema cannot express -------------------------------------------------
struct Checker {
  json& doc;
  const Registry& reg;
  std::vector<Problem>& out;
  std::set<std::string> registered_params = {};  // pointers of params checked by declaration

  void add(std::string ptr, std::string msg) { out.push_back({std::move(ptr), std::move(msg)}); }

  std::vector<std::string> material_names() const {
    std::vector<std::string> n;
    if (doc.contains("materials") && doc["materials"].is_object())
      for (auto it = doc["materials"].begin(); it != doc["materials"].end(); ++it) n.push_back(it.key());
    return n;
  }

  void material_ref(const json& v, const std::string& ptr) {
    if (!v.is_string()) return;  // the schema reports the type
    auto names = material_names();
    if (std::find(names.begin(), names.end(), v.get<std::string>()) == names.end())
      add(ptr, "no material named '" + v.get<std::string>() + "'; materials: " +
                   (names.empty() ? std::string("(none)") : join_list(names)));
  }

  std::vector<std::string> ids = {};

  void id_ref(const json& v, const std::string& ptr) {
    if (!v.is_string()) return;
    if (std::find(ids.begin(), ids.end(), v.get<std::string>()) == ids.end())
      add(ptr, "no component has id '" + v.get<std::string>() + "'; ids: " +
                   (ids.empty() ? std::string("(none)") : join_list(ids)));
  }

  void components() {
    if (!doc.contains("components") || !doc["components"].is_array()) return;
    auto& cs = doc["components"];
    std::map<std::string, std::size_t> first;
    for (std::size_t i = 0; i < cs.size(); ++i) {
      if (!cs[i].is_object() || !cs[i].contains("id") || !cs[i]["id"].is_string()) continue;
      std::string id = cs[i]["id"];
      if (first.count(id))
        add("/components/" + std::to_string(i) + "/id",
            "duplicate id '" + id + "' (also /components/" + std::to_string(first[id]) + "/id); ids must be unique");
      else
        first[id] = i, ids.push_back(id);
    }
    for (std::size_t i = 0; i < cs.size(); ++i) {
      auto& c = cs[i];
      std::string p = "/components/" + std::to_string(i);
      if (!c.is_object()) continue;
      if (c.contains("plugin") && c["plugin"].is_string()) {
        std::string name = c["plugin"];
        try {
          const LoadedPlugin& lp = reg.get(name);
          validate_and_fill(lp.info.params, c["params"], p + "/params", plugin_errors);
          registered_params.insert(p + "/params");
          for (auto& d : lp.info.params)
            if (d.type == ParamType::String && (d.name == "material" || d.name.ends_with("_material")) &&
                c["params"].is_object() && c["params"].contains(d.name))
            {
              material_ref(c["params"][d.name], p + "/params/" + esc(d.name));
              if (lp.info.category == "generator" && rigid_material(c["params"][d.name]))
                add(p + "/params/" + esc(d.name), "material '" + c["params"][d.name].get<std::string>() +
                                                      "' is rigid: a rigid material is for walls only; give the grains "
                                                      "a material with E and nu");
            }
        } catch (const PluginError& e) {
          add(p + "/plugin", e.what());
        }
      }
      if (c.contains("uses") && c["uses"].is_object())
        for (auto it = c["uses"].begin(); it != c["uses"].end(); ++it) {
          id_ref(it.value(), p + "/uses/" + esc(it.key()));
          if (it.value() == c.value("id", json())) add(p + "/uses/" + esc(it.key()), "a component cannot use itself");
        }
      if (c.contains("every")) every(c["every"], p + "/every");
    }
  }
  std::vector<std::string> plugin_errors = {};

  void every(const json& e, const std::string& ptr) {
    if (!e.is_object()) return;
    int kinds = e.contains("steps") + e.contains("time") + (e.contains("metric") || e.contains("delta"));
    if (kinds != 1)
      add(ptr, "expected exactly one of {\"steps\": N}, {\"time\": T} or {\"metric\": name, \"delta\": d}");
    else if (e.contains("metric") != e.contains("delta"))
      add(ptr, "a metric interval needs both \"metric\" and \"delta\"");
  }

  void condition(const json& c, const std::string& ptr, int depth = 0) {
    if (!c.is_object()) return;
    if (depth > 16) {  // the scheduler's limit too (end_condition.cpp)
      add(ptr, "end conditions nested more than 16 levels deep; flatten the any/all");
      return;
    }
    std::vector<std::string> kinds;
    for (auto k : {"steps", "time", "metric", "any", "all"})
      if (c.contains(k)) kinds.push_back(k);
    if (kinds.size() != 1) {
      add(ptr, "expected exactly one of steps, time, metric (with above or below), any, all (got " +
                   (kinds.empty() ? std::string("none") : join_list(kinds)) + ")");
    }
    bool metric = c.contains("metric");
    if (metric && c.contains("above") == c.contains("below"))
      add(ptr, "a metric condition needs exactly one of \"above\" or \"below\"");
    for (auto k : {"above", "below", "min_steps"})
      if (!metric && c.contains(k)) add(ptr + "/" + k, "only valid together with \"metric\"");
    for (auto k : {"any", "all"})
      if (c.contains(k) && c[k].is_array())
        for (std::size_t i = 0; i < c[k].size(); ++i)
          condition(c[k][i], ptr + "/" + k + "/" + std::to_string(i), depth + 1);
  }

  void stages() {
    if (!doc.contains("stages") || !doc["stages"].is_array()) return;
    auto& ss = doc["stages"];
    std::map<std::string, std::size_t> names;
    for (std::size_t i = 0; i < ss.size(); ++i) {
      auto& s = ss[i];
      std::string p = "/stages/" + std::to_string(i);
      if (!s.is_object()) continue;
      if (s.contains("name") && s["name"].is_string()) {
        std::string n = s["name"];
        if (names.count(n))
          add(p + "/name", "duplicate stage name '" + n + "' (also /stages/" + std::to_string(names[n]) + "/name)");
        else
          names[n] = i;
      }
      if (s.contains("components") && s["components"].is_array())
        for (std::size_t k = 0; k < s["components"].size(); ++k)
          id_ref(s["components"][k], p + "/components/" + std::to_string(k));
      if (s.contains("until")) condition(s["until"], p + "/until");
      if (s.contains("materials") && s["materials"].is_object()) {
        for (auto it = s["materials"].begin(); it != s["materials"].end(); ++it) {
          std::string mp = p + "/materials/" + esc(it.key());
          material_ref(it.key(), mp);
          if (!it.value().is_object() || !doc["materials"].contains(it.key())) continue;
          const json& base = doc["materials"][it.key()];
          for (auto pr = it.value().begin(); pr != it.value().end(); ++pr)
            if (!base.is_object() || !base.contains(pr.key()))
              add(mp + "/" + esc(pr.key()), "material '" + it.key() + "' has no property '" + pr.key() +
                                                "' to override; set it under /materials/" + esc(it.key()) + " first");
        }
      }
    }
  }

  bool rigid_material(const json& name) const {
    if (!name.is_string() || !doc.contains("materials") || !doc["materials"].is_object()) return false;
    const std::string n = name.get<std::string>();
    if (!doc["materials"].contains(n)) return false;
    const json& m = doc["materials"][n];
    return m.is_object() && m.contains("rigid") && m["rigid"] == true;
  }

  // A rigid material carries no elastic constants (they would be ignored: say so).
  void rigid_materials() {
    if (!doc.contains("materials") || !doc["materials"].is_object()) return;
    for (auto it = doc["materials"].begin(); it != doc["materials"].end(); ++it)
      if (it.value().is_object() && it.value().contains("rigid") && it.value()["rigid"] == true)
        for (const char* k : {"E", "nu"})
          if (it.value().contains(k))
            add("/materials/" + esc(it.key()) + "/" + k, std::string("a rigid material is infinitely stiff and has no ") +
                                                            k + "; remove it, or remove rigid");
  }

  // /material_pairs: two known materials, each pair once.
  void material_pairs() {
    if (!doc.contains("material_pairs") || !doc["material_pairs"].is_array()) return;
    const json& list = doc["material_pairs"];
    std::map<std::pair<std::string, std::string>, std::size_t> seen;
    for (std::size_t k = 0; k < list.size(); ++k) {
      const std::string p = "/material_pairs/" + std::to_string(k);
      if (!list[k].is_object() || !list[k].contains("materials") || !list[k]["materials"].is_array() ||
          list[k]["materials"].size() != 2)
        continue;  // the schema reports the shape
      for (const char* own : {"E", "nu", "density", "rigid"})
        if (list[k].contains(own))
          add(p + "/" + own, std::string("is a material's own property, not a pair's; set it under /materials/<name>/") + own);
      const json& ms = list[k]["materials"];
      material_ref(ms[0], p + "/materials/0");
      material_ref(ms[1], p + "/materials/1");
      if (!ms[0].is_string() || !ms[1].is_string()) continue;
      std::string a = ms[0], b = ms[1];
      if (b < a) std::swap(a, b);
      auto [it, fresh] = seen.emplace(std::make_pair(a, b), k);
      if (!fresh)
        add(p + "/materials", "the pair " + a + ", " + b + " is already set by /material_pairs/" +
                                  std::to_string(it->second) + "; give each pair once");
    }
  }

  void walls() {
    if (!doc.contains("walls") || !doc["walls"].is_object()) return;
    auto& w = doc["walls"];
    if (w.contains("cuboid") && w["cuboid"].is_object() && w["cuboid"].contains("material"))
      material_ref(w["cuboid"]["material"], "/walls/cuboid/material");
    if (w.contains("cuboid") && w["cuboid"].is_object()) {
      auto& c = w["cuboid"];
      // The cell's walls move by a servo (their normal speed); a prescribed motion is a plane's.
      for (const char* k : {"velocity", "angular_velocity"})
        if (c.contains(k))
          add("/walls/cuboid/" + std::string(k),
              "a prescribed " + std::string(k) + " is only for planes (/walls/planes/<k>/" + k +
                  "); the cuboid cell's walls are moved by a servo component (docs/servos.md)");
      if (c.contains("lo") && c.contains("hi") && c["lo"].is_array() && c["hi"].is_array() &&
          c["lo"].size() == 3 && c["hi"].size() == 3)
        for (int a = 0; a < 3; ++a)
          if (c["lo"][a].is_number() && c["hi"][a].is_number() && !(c["hi"][a].get<double>() > c["lo"][a].get<double>()))
            add("/walls/cuboid/hi/" + std::to_string(a), "must be greater than lo[" + std::to_string(a) + "] (" +
                                                             c["lo"][a].dump() + "), got " + c["hi"][a].dump());
    }
    if (w.contains("planes") && w["planes"].is_array())
      for (std::size_t i = 0; i < w["planes"].size(); ++i) {
        auto& pl = w["planes"][i];
        std::string p = "/walls/planes/" + std::to_string(i);
        if (!pl.is_object()) continue;
        if (pl.contains("material")) material_ref(pl["material"], p + "/material");
        if (pl.contains("normal") && pl["normal"].is_array() && pl["normal"].size() == 3) {
          double n2 = 0;
          for (auto& x : pl["normal"]) n2 += x.is_number() ? x.get<double>() * x.get<double>() : 1;
          if (n2 == 0) add(p + "/normal", "must not be the zero vector");
        }
      }
  }
};

// ---- valijson's errors as readable messages -------------------------------------------
std::string to_pointer(const std::vector<std::string>& context) {
  std::string p;
  for (auto& c : context) {
    if (c == "<root>") continue;
    std::string key = c.size() >= 2 && c.front() == '[' && c.back() == ']' ? c.substr(1, c.size() - 2) : c;
    p += "/" + esc(key);
  }
  return p;
}

const json* resolve_ref(const json& root, const json* node) {
  while (node && node->is_object() && node->contains("$ref")) {
    std::string ref = (*node)["$ref"];
    node = &root.at(json::json_pointer(ref.substr(1)));
  }
  return node;
}

// The schema node describing the instance at `ptr` (following properties, items,
// additionalProperties and $ref; not the combinators). nullptr when unknown.
const json* schema_at(const json& root, const std::string& ptr) {
  const json* node = &root;
  json::json_pointer jp(ptr);
  std::vector<std::string> tokens;
  for (auto p = jp; !p.empty(); p = p.parent_pointer()) tokens.insert(tokens.begin(), p.back());
  for (auto& t : tokens) {
    node = resolve_ref(root, node);
    if (!node || !node->is_object()) return nullptr;
    if (node->contains("properties") && (*node)["properties"].contains(t)) node = &(*node)["properties"][t];
    else if (node->contains("additionalProperties") && (*node)["additionalProperties"].is_object())
      node = &(*node)["additionalProperties"];
    else if (node->contains("items")) node = &(*node)["items"];
    else return nullptr;
  }
  return resolve_ref(root, node);
}

std::string type_phrase(const json& s) {
  if (s.contains("enum")) return "one of " + s["enum"].dump();
  if (!s.contains("type")) return "a different value";
  std::string t = s["type"];
  if (t == "array" && s.contains("items") && s["items"].contains("type")) {
    std::string n = s.contains("minItems") && s.contains("maxItems") && s["minItems"] == s["maxItems"]
                        ? s["minItems"].dump() + " "
                        : "";
    return "an array of " + n + s["items"]["type"].get<std::string>() + "s";
  }
  if (t == "object") return "an object";
  if (t == "integer") return "an integer";
  if (t == "boolean") return "true or false";
  return "a " + t;
}

bool starts(const std::string& s, const std::string& p) { return s.rfind(p, 0) == 0; }

std::string after(const std::string& s, const std::string& p) { return s.substr(p.size()); }

std::string quoted_tail(const std::string& s) {  // "...: 'foo'." -> foo
  auto a = s.rfind(": '");
  if (a == std::string::npos) return "";
  std::string t = s.substr(a + 3);
  while (!t.empty() && (t.back() == '.' || t.back() == '\'')) t.pop_back();
  return t;
}

std::string strip_zeros(std::string n) {  // valijson prints std::to_string(double): 0.000000
  if (n.find('.') != std::string::npos) {
    while (!n.empty() && n.back() == '0') n.pop_back();
    if (!n.empty() && n.back() == '.') n.pop_back();
  }
  return n;
}

// Returns false for messages to drop (wrappers around more specific errors, alternatives
// of a oneOf that the Checker explains better).
bool rewrite(const json& schema, const json& doc, Problem& p) {
  const json* node = schema_at(schema, p.ptr);
  json none;
  const json& v = doc.contains(json::json_pointer(p.ptr)) ? doc.at(json::json_pointer(p.ptr)) : none;
  const std::string& d = p.msg;
  if (starts(d, "Missing required property '")) {
    std::string key = d.substr(27, d.find('\'', 27) - 27);
    bool top_required = node && node->contains("required") &&
                        std::find((*node)["required"].begin(), (*node)["required"].end(), key) != (*node)["required"].end();
    if (!top_required) return false;  // one alternative of a oneOf: explained by the Checker
    std::string what;
    if (node->contains("properties") && (*node)["properties"].contains(key))
      what = "; expected " + type_phrase(*resolve_ref(schema, &(*node)["properties"][key]));
    p.ptr += "/" + esc(key);  // name the missing key itself
    p.msg = "missing required key" + what;
    return true;
  }
  if (starts(d, "Object contains a property that could not be validated")) {
    std::string key = quoted_tail(d);
    std::vector<std::string> allowed;
    if (node && node->contains("properties"))
      for (auto it = (*node)["properties"].begin(); it != (*node)["properties"].end(); ++it) allowed.push_back(it.key());
    p.ptr += "/" + esc(key);
    p.msg = "unknown key '" + key + "'" + (allowed.empty() ? "" : "; allowed here: " + join_list(allowed));
    return true;
  }
  if (starts(d, "Value type not permitted")) {
    p.msg = "expected " + (node ? type_phrase(*node) : std::string("another type")) + " (got " + describe(v) + ")";
    return true;
  }
  if (starts(d, "Failed to match against any enum values")) {
    p.msg = "must be one of " + (node && node->contains("enum") ? (*node)["enum"].dump() : std::string("the allowed values")) +
            " (got " + v.dump() + ")";
    return true;
  }
  static const std::pair<const char*, const char*> bounds[] = {
      {"Expected number greater than or equal to ", ">= "}, {"Expected number greater than ", "> "},
      {"Expected number less than or equal to ", "<= "}, {"Expected number less than ", "< "}};
  for (auto& [prefix, op] : bounds)
    if (starts(d, prefix)) {
      p.msg = "must be " + std::string(op) + strip_zeros(after(d, prefix)) + " (got " + v.dump() + ")";
      return true;
    }
  if (starts(d, "Array should contain no fewer than") || starts(d, "Array should contain no more than")) {
    std::string n;
    if (node && node->contains("minItems") && node->contains("maxItems") && (*node)["minItems"] == (*node)["maxItems"])
      n = "must have " + (*node)["minItems"].dump() + " elements";
    else if (node && starts(d, "Array should contain no fewer than") && node->contains("minItems"))
      n = "must have at least " + (*node)["minItems"].dump() + " element(s)";
    else if (node && node->contains("maxItems"))
      n = "must have at most " + (*node)["maxItems"].dump() + " elements";
    p.msg = (n.empty() ? "wrong number of elements" : n) + " (got " + std::to_string(v.size()) + ")";
    return true;
  }
  if (starts(d, "Failed to match regex specified by 'pattern'")) {
    p.msg = "not allowed here (got " + v.dump() + "): " +
            (node && node->contains("description") ? (*node)["description"].get<std::string>()
                                                    : "must match " + (node ? (*node)["pattern"].dump() : std::string("the pattern")));
    return true;
  }
  if (starts(d, "Object should have no fewer than")) { p.msg = "must not be empty"; return true; }
  if (starts(d, "String should be no fewer than")) { p.msg = "must not be empty"; return true; }
  if (starts(d, "Elements at indexes")) { p.msg = "each entry may appear only once (" + d + ")"; return true; }
  if (starts(d, "Failed to match expected value set by 'const'")) return false;  // if/then probes
  if (starts(d, "Missing dependency")) return false;  // conditions and intervals: the Checker explains
  return true;  // wrappers ("Failed to validate ..."): dropped later when more specific ones exist
}

bool is_wrapper(const std::string& d) {
  return starts(d, "Failed to validate") || starts(d, "Cannot validate item");
}

std::vector<Problem> schema_problems(const json& schema_json, const json& doc) {
  valijson::Schema schema;
  valijson::SchemaParser parser(valijson::SchemaParser::kDraft7);
  valijson::adapters::NlohmannJsonAdapter sa(schema_json);
  parser.populateSchema(sa, schema);
  valijson::Validator validator;
  valijson::ValidationResults results;
  valijson::adapters::NlohmannJsonAdapter da(doc);
  validator.validate(schema, da, &results);
  std::vector<Problem> raw;
  valijson::ValidationResults::Error e;
  while (results.popError(e)) raw.push_back({to_pointer(e.context), e.description});
  std::vector<Problem> out;
  for (auto& p : raw) {
    if (is_wrapper(p.msg)) {
      bool specific = false;
      for (auto& q : raw)
        specific = specific || (!is_wrapper(q.msg) && (q.ptr == p.ptr || starts(q.ptr, p.ptr + "/")));
      if (specific) continue;
      p.msg = "does not match the layout in docs/experiment-graph.md (" + p.msg + ")";
      p.generic = true;
      out.push_back(p);
      continue;
    }
    if (rewrite(schema_json, doc, p)) out.push_back(p);
  }
  return out;
}

bool under(const std::string& ptr, const std::string& base) { return ptr == base || starts(ptr, base + "/"); }

}  // namespace

std::vector<std::string> validate_experiment(json& doc, const Registry& reg) {
  if (!doc.is_object()) return {"(document): expected an object with experiment, materials, dem, components, stages"};
  fill_core_defaults(doc);
  std::vector<Problem> own;
  Checker ck{doc, reg, own};
  ck.components();
  ck.stages();
  ck.walls();
  ck.rigid_materials();
  ck.material_pairs();
  // Declaration messages (validate_and_fill) are already "<pointer>: message".
  for (auto& m : ck.plugin_errors) {
    auto colon = m.find(": ");
    own.push_back({m.substr(0, colon), m.substr(colon + 2)});
  }
  std::vector<Problem> all = own;
  for (auto& p : schema_problems(experiment_schema(reg), doc)) {
    bool covered = false;
    for (auto& base : ck.registered_params) covered = covered || under(p.ptr, base);
    for (auto& o : own) covered = covered || o.ptr == p.ptr;
    // a generic wrapper (e.g. oneOf of an end condition) the Checker already explained
    for (auto& o : own) covered = covered || (p.generic && under(o.ptr, p.ptr));
    if (!covered) all.push_back(p);
  }
  std::stable_sort(all.begin(), all.end(), [](auto& a, auto& b) { return a.ptr < b.ptr; });
  std::vector<std::string> out;
  for (auto& p : all) {
    std::string m = (p.ptr.empty() ? std::string("(document)") : p.ptr) + ": " + p.msg;
    if (std::find(out.begin(), out.end(), m) == out.end()) out.push_back(m);
  }
  return out;
}

json resolve_experiment(const std::string& path, const std::vector<std::string>& overrides, const Registry& reg) {
  std::vector<std::string> errors;
  json doc = load_with_overrides(path, overrides, errors);
  if (errors.empty()) errors = validate_experiment(doc, reg);
  if (!errors.empty()) {
    for (auto& e : errors) e = path + ": " + e;
    throw InputError(errors);
  }
  return doc;
}

}  // namespace grainlab
