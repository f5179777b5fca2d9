// Validation of experiment documents: a good document passes with defaults filled; a
// table of bad documents, each with the JSON pointer and message expected.
#include <gtest/gtest.h>

#include <functional>
#include <grainlab/errors.hpp>
#include <grainlab/experiment.hpp>

#include "test_util.hpp"

using namespace grainlab;
using cfgtest::has_message;

namespace {
json good() {
  return json::parse(R"({
    "experiment": "probe_run",
    "materials": {"sand": {"E": 7e7, "nu": 0.3, "density": 2650, "mu_s": 0.5},
                  "wall": {"E": 7e7, "nu": 0.3, "density": 2650, "mu_s": 0.0}},
    "walls": {"cuboid": {"lo": [0, 0, 0], "hi": [1, 1, 1], "material": "wall", "omit": ["z_hi"]},
              "planes": [{"name": "floor", "point": [0, 0, 0], "normal": [0, 0, 1], "material": "wall"}]},
    "dem": {"dt": 1e-6},
    "components": [
      {"id": "probe", "plugin": "sink/config_probe", "params": {"E": 1e9}, "every": {"steps": 100}},
      {"id": "probe2", "plugin": "sink/config_probe", "params": {"E": 1e9, "mode": "exact"},
       "uses": {"peer": "probe"}, "every": {"metric": "axial_strain", "delta": 1e-3}}
    ],
    "stages": [
      {"name": "settle", "components": ["probe"], "until": {"steps": 10},
       "materials": {"sand": {"mu_s": 0.05}}},
      {"name": "shear", "components": ["probe", "probe2"],
       "until": {"any": [{"metric": "axial_strain", "above": 0.2, "min_steps": 5}, {"time": 1.0}]},
       "max_steps": 100000, "on_max_steps": "continue"}
    ],
    "outputs": {"flush_every_steps": 1000}
  })");
}

struct Case {
  const char* what;
  std::function<void(json&)> edit;
  const char* pointer;
  const char* fragment;
  // Messages in all: more than 1 where the mistake has consequences (a renamed id leaves
  // its references dangling), each of which is reported too.
  std::size_t count = 1;
};

const Case kCases[] = {
    {"missing name", [](json& d) { d.erase("experiment"); }, "/experiment", "missing required key; expected a string"},
    {"unknown top key", [](json& d) { d["materails"] = json::object(); }, "/materails", "unknown key 'materails'; allowed here:"},
    {"dt negative", [](json& d) { d["dem"]["dt"] = -1; }, "/dem/dt", "must be > 0 (got -1)"},
    {"dt a string", [](json& d) { d["dem"]["dt"] = "fast"; }, "/dem/dt", "expected a number (got string \"fast\")"},
    {"dt fraction zero", [](json& d) { d["dem"]["dt_fraction"] = 0; }, "/dem/dt_fraction", "must be > 0"},
    {"dem unknown key", [](json& d) { d["dem"]["skn"] = 1; }, "/dem/skn", "unknown key 'skn'; allowed here: allow_unsafe_dt, dt"},
    {"dem safety out of range", [](json& d) { d["dem"]["dt_safety"] = 0; }, "/dem/dt_safety", "must be > 0"},
    {"param below minimum", [](json& d) { d["components"][0]["params"]["mu_s"] = -1; }, "/components/0/params/mu_s", "must be >= 0 and <= 2 (got -1)"},
    {"param above maximum", [](json& d) { d["components"][0]["params"]["mu_s"] = 3; }, "/components/0/params/mu_s", "must be >= 0 and <= 2 (got 3)"},
    {"param exclusive min", [](json& d) { d["components"][0]["params"]["scale"] = 0; }, "/components/0/params/scale", "must be > 0 (got 0)"},
    {"unknown param", [](json& d) { d["components"][0]["params"]["mu_x"] = 1; }, "/components/0/params/mu_x", "unknown parameter; this plugin's parameters are mu_s, scale"},
    {"required param", [](json& d) { d["components"][0]["params"].erase("E"); }, "/components/0/params/E", "missing required parameter; expected number in Pa"},
    {"choice", [](json& d) { d["components"][0]["params"]["mode"] = "slow"; }, "/components/0/params/mode", "must be one of fast, exact (got \"slow\")"},
    {"array size", [](json& d) { d["components"][0]["params"]["lo"] = {1, 2}; }, "/components/0/params/lo", "must have 3 elements (got 2)"},
    {"array element", [](json& d) { d["components"][0]["params"]["cells"] = {0, 2}; }, "/components/0/params/cells/0", "must be >= 1 (got 0)"},
    {"integer param", [](json& d) { d["components"][0]["params"]["count"] = 2.5; }, "/components/0/params/count", "expected an integer"},
    {"bool param", [](json& d) { d["components"][0]["params"]["flag"] = "yes"; }, "/components/0/params/flag", "expected true or false"},
    {"params not object", [](json& d) { d["components"][0]["params"] = 3; }, "/components/0/params", "expected an object of parameters"},
    {"unknown plugin", [](json& d) { d["components"][0]["plugin"] = "sink/nope"; }, "/components/0/plugin", "unknown plugin 'sink/nope'; known sink plugins: sink/config_probe"},
    {"plugin of empty category", [](json& d) { d["components"][0]["plugin"] = "drag/ergun"; }, "/components/0/plugin", "known drag plugins: (none)"},
    {"plugin name form", [](json& d) { d["components"][0]["plugin"] = "probe"; }, "/components/0/plugin", "is not of the form 'category/name'"},
    {"plugin category", [](json& d) { d["components"][0]["plugin"] = "solver/x"; }, "/components/0/plugin", "unknown category 'solver'"},
    {"duplicate id", [](json& d) { d["components"][1]["id"] = "probe"; }, "/components/1/id", "duplicate id 'probe' (also /components/0/id)", 3},
    {"missing id", [](json& d) { d["components"][0].erase("id"); }, "/components/0/id", "missing required key", 4},
    {"component not object", [](json& d) { d["components"][1] = 7; }, "/components/1", "expected an object (got number 7)", 2},
    {"component unknown key", [](json& d) { d["components"][0]["with"] = {"x"}; }, "/components/0/with", "unknown key 'with'; allowed here: every, id, params, plugin, uses"},
    {"uses unknown id", [](json& d) { d["components"][1]["uses"]["peer"] = "ghost"; }, "/components/1/uses/peer", "no component has id 'ghost'; ids: probe, probe2"},
    {"uses itself", [](json& d) { d["components"][1]["uses"]["peer"] = "probe2"; }, "/components/1/uses/peer", "cannot use itself"},
    {"every zero", [](json& d) { d["components"][0]["every"] = {{"steps", 0}}; }, "/components/0/every/steps", "must be >= 1 (got 0)"},
    {"every two kinds", [](json& d) { d["components"][0]["every"] = {{"steps", 5}, {"time", 1.0}}; }, "/components/0/every", "expected exactly one of"},
    {"every metric without delta", [](json& d) { d["components"][1]["every"].erase("delta"); }, "/components/1/every", "needs both \"metric\" and \"delta\""},
    {"param material", [](json& d) { d["components"][0]["params"]["material"] = "clay"; }, "/components/0/params/material", "no material named 'clay'; materials: sand, wall"},
    {"wall material", [](json& d) { d["walls"]["cuboid"]["material"] = "steel"; }, "/walls/cuboid/material", "no material named 'steel'"},
    {"plane material", [](json& d) { d["walls"]["planes"][0]["material"] = "steel"; }, "/walls/planes/0/material", "no material named 'steel'"},
    {"cuboid inverted", [](json& d) { d["walls"]["cuboid"]["hi"][2] = -1; }, "/walls/cuboid/hi/2", "must be greater than lo[2]"},
    {"cuboid short", [](json& d) { d["walls"]["cuboid"]["lo"] = {0, 0}; }, "/walls/cuboid/lo", "must have 3 elements (got 2)"},
    {"omit face", [](json& d) { d["walls"]["cuboid"]["omit"] = {"top"}; }, "/walls/cuboid/omit/0", "must be one of [\"x_lo\""},
    {"zero normal", [](json& d) { d["walls"]["planes"][0]["normal"] = {0, 0, 0}; }, "/walls/planes/0/normal", "must not be the zero vector"},
    {"material property type", [](json& d) { d["materials"]["sand"]["E"] = "stiff"; }, "/materials/sand/E", "expected a number"},
    {"no materials", [](json& d) { d["materials"] = json::object(); }, "/materials", "must not be empty", 6},
    {"gravity size", [](json& d) { d["gravity"] = {0, 0}; }, "/gravity", "must have 3 elements (got 2)"},
    {"no stages", [](json& d) { d["stages"] = json::array(); }, "/stages", "at least 1"},
    {"stage unknown component", [](json& d) { d["stages"][1]["components"][1] = "ghost"; }, "/stages/1/components/1", "no component has id 'ghost'"},
    {"stage duplicate name", [](json& d) { d["stages"][1]["name"] = "settle"; }, "/stages/1/name", "duplicate stage name 'settle'"},
    {"stage without until", [](json& d) { d["stages"][0].erase("until"); }, "/stages/0/until", "missing required key"},
    {"until two kinds", [](json& d) { d["stages"][0]["until"] = {{"steps", 5}, {"time", 1.0}}; }, "/stages/0/until", "expected exactly one of steps, time, metric (with above or below), any, all (got steps, time)"},
    {"until empty", [](json& d) { d["stages"][0]["until"] = json::object(); }, "/stages/0/until", "(got none)"},
    {"metric without bound", [](json& d) { d["stages"][1]["until"]["any"][0].erase("above"); }, "/stages/1/until/any/0", "needs exactly one of \"above\" or \"below\""},
    {"above without metric", [](json& d) { d["stages"][0]["until"]["above"] = 1; }, "/stages/0/until/above", "only valid together with \"metric\""},
    {"until unknown key", [](json& d) { d["stages"][0]["until"]["stepz"] = 1; }, "/stages/0/until/stepz", "unknown key 'stepz'"},
    {"until steps type", [](json& d) { d["stages"][0]["until"]["steps"] = "ten"; }, "/stages/0/until/steps", "expected an integer (got string \"ten\")"},
    {"on_max_steps", [](json& d) { d["stages"][1]["on_max_steps"] = "maybe"; }, "/stages/1/on_max_steps", "must be one of [\"fail\",\"continue\"] (got \"maybe\")"},
    {"stage material unknown", [](json& d) { d["stages"][0]["materials"]["clay"] = {{"mu_s", 0.1}}; }, "/stages/0/materials/clay", "no material named 'clay'"},
    {"stage material property", [](json& d) { d["stages"][0]["materials"]["sand"]["mu_x"] = 0.1; }, "/stages/0/materials/sand/mu_x", "material 'sand' has no property 'mu_x'"},
    {"pair unknown material", [](json& d) { d["material_pairs"] = json::parse(R"([{"materials": ["sand", "clay"], "restitution": 0.3}])"); }, "/material_pairs/0/materials/1", "no material named 'clay'"},
    {"pair given twice", [](json& d) { d["material_pairs"] = json::parse(R"([{"materials": ["sand", "wall"], "mu_s": 0.1}, {"materials": ["wall", "sand"], "restitution": 0.5}])"); }, "/material_pairs/1/materials", "the pair sand, wall is already set by /material_pairs/0"},
    {"pair restitution range", [](json& d) { d["material_pairs"] = json::parse(R"([{"materials": ["sand", "wall"], "restitution": 1.5}])"); }, "/material_pairs/0/restitution", "1.5"},
    {"pair own property", [](json& d) { d["material_pairs"] = json::parse(R"([{"materials": ["sand", "wall"], "E": 1e9}])"); }, "/material_pairs/0/E", "is a material's own property"},
    {"pair of one", [](json& d) { d["material_pairs"] = json::parse(R"([{"materials": ["sand"], "mu_s": 0.2}])"); }, "/material_pairs/0/materials", "2"},
    {"rigid with elastic constants", [](json& d) { d["materials"]["wall"]["rigid"] = true; }, "/materials/wall/E", "a rigid material is infinitely stiff and has no E", 2},
    {"rigid not a boolean", [](json& d) { d["materials"]["wall"]["rigid"] = 1; }, "/materials/wall/rigid", "expected true or false"},
    {"outputs type", [](json& d) { d["outputs"]["checkpoint"] = 1; }, "/outputs/checkpoint", "expected true or false (got number 1)"},
};
}  // namespace

TEST(Validation, GoodDocumentPassesAndDefaultsAreFilled) {
  json d = good();
  auto errs = validate_experiment(d, cfgtest::probe_registry());
  for (auto& e : errs) ADD_FAILURE() << e;
  EXPECT_EQ(d["gravity"], json::array({0, 0, 0}));
  EXPECT_EQ(d["dem"]["dt_safety"], 0.25);
  EXPECT_EQ(d["dem"]["max_overlap_fraction"], 0.1);
  EXPECT_EQ(d["dem"]["sort_every"], 10);
  EXPECT_EQ(d["dem"]["allow_unsafe_dt"], false);
  EXPECT_EQ(d["outputs"]["checkpoint"], true);
  EXPECT_EQ(d["outputs"]["snapshots_every_steps"], 0);
  EXPECT_EQ(d["stages"][0]["on_max_steps"], "fail");
  EXPECT_EQ(d["stages"][1]["on_max_steps"], "continue");
  auto& p = d["components"][0]["params"];
  EXPECT_EQ(p["mu_s"], 0.5);
  EXPECT_EQ(p["count"], 10);
  EXPECT_EQ(p["cells"], json::array({2, 2}));
  EXPECT_EQ(p["E"], 1e9);
  // validating the filled document again changes nothing (defaults are stable)
  json again = d;
  EXPECT_TRUE(validate_experiment(again, cfgtest::probe_registry()).empty());
  EXPECT_EQ(again, d);
}

TEST(Validation, TableOfBadDocuments) {
  for (const auto& c : kCases) {
    json d = good();
    c.edit(d);
    auto errs = validate_experiment(d, cfgtest::probe_registry());
    std::string all;
    for (auto& e : errs) all += "\n    " + e;
    EXPECT_TRUE(has_message(errs, c.pointer, c.fragment))
        << c.what << ": expected " << c.pointer << ": ..." << c.fragment << "...; got:" << all;
    // no wrapper noise from the schema combinators, no raw validator texts
    EXPECT_EQ(errs.size(), c.count) << c.what << ":" << all;
    for (auto& e : errs) {
      EXPECT_EQ(e.find("Failed to"), std::string::npos) << e;
      EXPECT_EQ(e.find("does not match the layout"), std::string::npos) << e;
    }
  }
}

TEST(Validation, ReportsAllProblemsAtOnce) {
  json d = good();
  d["dem"]["dt"] = 0;
  d["components"][0]["params"]["mu_s"] = -1;
  d["stages"][0]["components"][0] = "ghost";
  auto errs = validate_experiment(d, cfgtest::probe_registry());
  EXPECT_EQ(errs.size(), 3u);
  EXPECT_TRUE(has_message(errs, "/dem/dt", "must be > 0"));
  EXPECT_TRUE(has_message(errs, "/components/0/params/mu_s", "must be >= 0"));
  EXPECT_TRUE(has_message(errs, "/stages/0/components/0", "no component has id 'ghost'"));
}

TEST(Validation, NotAnObject) {
  json d = json::array();
  auto errs = validate_experiment(d, cfgtest::probe_registry());
  ASSERT_EQ(errs.size(), 1u);
  EXPECT_NE(errs[0].find("(document): expected an object"), std::string::npos);
}

TEST(Validation, ResolveAppliesOverridesThenValidates) {
  auto path = cfgtest::temp_file("resolve.json", to_json_text(good()));
  json r = resolve_experiment(path, {"/dem/dt=2e-6", "/components/0/params/mode=exact"}, cfgtest::probe_registry());
  EXPECT_EQ(r["dem"]["dt"], 2e-6);
  EXPECT_EQ(r["components"][0]["params"]["mode"], "exact");
  EXPECT_EQ(r["components"][0]["params"]["count"], 10);  // defaults recorded
  try {
    resolve_experiment(path, {"/components/0/params/mu_s=-1", "/nope/x=1"}, cfgtest::probe_registry());
    FAIL();
  } catch (const InputError& e) {
    ASSERT_EQ(e.messages.size(), 1u);  // a broken override stops before validation
    EXPECT_NE(e.messages[0].find("/nope does not exist"), std::string::npos) << e.what();
  }
  try {
    resolve_experiment(path, {"/components/0/params/mu_s=-1"}, cfgtest::probe_registry());
    FAIL();
  } catch (const InputError& e) {
    ASSERT_EQ(e.messages.size(), 1u);
    EXPECT_EQ(e.messages[0], path + ": /components/0/params/mu_s: must be >= 0 and <= 2 (got -1)");
  }
  auto xml = cfgtest::temp_file("resolve.xml", json_to_xml(good()));
  EXPECT_EQ(resolve_experiment(xml, {"/dem/dt=2e-6", "/components/0/params/mode=exact"}, cfgtest::probe_registry()), r);
}
