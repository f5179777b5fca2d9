// The sweep block's expansion (framework/src/sweep): variant counts for grid and zip, labels
// and folders, the component swap, pointer and param axes, and where bad input is reported.
#include <gtest/gtest.h>

#include <fstream>
#include <grainlab/errors.hpp>
#include <grainlab/experiment.hpp>
#include <grainlab/registry.hpp>
#include <grainlab/sweep.hpp>
#include <unistd.h>

using namespace grainlab;

namespace {

const Registry& plugins() {
  static Registry r = [] {
    Registry x;
    x.scan({GRAINLAB_TEST_PLUGIN_DIR});
    return x;
  }();
  return r;
}

json base() {
  return json::parse(R"({
    "experiment": "base",
    "materials": {"sand": {"E": 1e7, "nu": 0.3, "density": 2650}},
    "walls": {"cuboid": {"lo": [0, 0, 0], "hi": [0.01, 0.01, 0.01], "material": "sand"}},
    "dem": {"dt": 1e-6, "dt_fraction": 0.2},
    "components": [
      {"id": "gen", "plugin": "generator/random_loose", "params": {"count": 10, "psd": "nevada_sand_x10", "material": "sand"}},
      {"id": "hertz", "plugin": "contact/hertz_mindlin"},
      {"id": "drag", "plugin": "drag/gidaspow", "params": {"switch_fraction": 0.7}},
      {"id": "fluid", "plugin": "fluid/piso_compressible", "params": {"cells": [4, 4, 4], "correctors": 2},
       "every": {"steps": 5}, "uses": {"drag": "drag"}}
    ],
    "stages": [{"name": "s", "components": ["gen", "hertz", "fluid"], "until": {"steps": 1}}]
  })");
}

json with_sweep(json sweep) {
  json d = base();
  d["sweep"] = std::move(sweep);
  return d;
}

json two_by_three() {
  return {{"axes",
           {{{"name", "fluid"}, {"component", "fluid"},
             {"values", {{{"plugin", "fluid/cvode_compressible"}}, {{"plugin", "fluid/piso_compressible"}}}}},
            {{"name", "dt"}, {"pointer", "/dem/dt_fraction"}, {"values", {0.1, 0.25, 1e-05}}}}}};
}

std::vector<std::string> messages_of(const json& d) {
  try {
    expand_sweep(d);
  } catch (const InputError& e) {
    return e.messages;
  }
  return {};
}

std::string joined(const std::vector<std::string>& m) {
  std::string s;
  for (auto& x : m) s += x + "\n";
  return s;
}

std::string temp_doc(const json& d) {
  std::string p = testing::TempDir() + "sweep_expand_" + std::to_string(::getpid()) + ".json";
  std::ofstream(p) << d.dump(2);
  return p;
}

}  // namespace

TEST(SweepExpand, GridIsTheCartesianProductLastAxisFastest) {
  Sweep s = expand_sweep(with_sweep(two_by_three()));
  ASSERT_EQ(s.variants.size(), 6u);
  EXPECT_EQ(s.name, "base");  // default: the experiment
  EXPECT_EQ(s.variants[0].label, "fluid=cvode_compressible,dt=0.1");
  EXPECT_EQ(s.variants[1].label, "fluid=cvode_compressible,dt=0.25");
  EXPECT_EQ(s.variants[2].label, "fluid=cvode_compressible,dt=1e-05");  // shortest round trip
  EXPECT_EQ(s.variants[3].label, "fluid=piso_compressible,dt=0.1");
  EXPECT_EQ(s.variants[5].folder, "005_fluid=piso_compressible-dt=1e-05");
  EXPECT_EQ(s.variants[4].doc["experiment"], "base[fluid=piso_compressible,dt=0.25]");
  EXPECT_EQ(s.variants[4].doc["dem"]["dt_fraction"], 0.25);
  EXPECT_FALSE(s.variants[4].doc.contains("sweep"));
  EXPECT_EQ(s.variants[4].changes[1], (std::pair<std::string, std::string>("dt", "0.25")));
}

TEST(SweepExpand, ZipTakesAxesTogetherAndNeedsEqualLengths) {
  json sw = two_by_three();
  sw["combine"] = "zip";
  sw["axes"][1]["values"] = {0.1, 0.3};
  Sweep s = expand_sweep(with_sweep(sw));
  ASSERT_EQ(s.variants.size(), 2u);
  EXPECT_EQ(s.variants[1].label, "fluid=piso_compressible,dt=0.3");
  sw["axes"][1]["values"] = {0.1, 0.2, 0.3};
  auto m = messages_of(with_sweep(sw));
  ASSERT_EQ(m.size(), 1u);
  EXPECT_NE(m[0].find("/sweep/axes/1/values: zip needs axes of equal length"), std::string::npos) << m[0];
}

TEST(SweepExpand, ASwapReplacesPluginAndParamsAndKeepsTheRest) {
  json sw = {{"axes",
              {{{"name", "fluid"}, {"component", "fluid"},
                {"values", {{{"plugin", "fluid/cvode_compressible"}, {"params", {{"cells", {2, 2, 2}}}}},
                            {{"plugin", "fluid/piso_compressible"}, {"every", {{"steps", 2}}}}}}}}}};
  Sweep s = expand_sweep(with_sweep(sw));
  const json& c0 = s.variants[0].doc["components"][3];
  EXPECT_EQ(c0["plugin"], "fluid/cvode_compressible");
  EXPECT_EQ(c0["params"], json({{"cells", {2, 2, 2}}}));  // correctors (a PISO param) gone
  EXPECT_EQ(c0["every"], json({{"steps", 5}}));            // not in the value: kept
  EXPECT_EQ(c0["uses"], json({{"drag", "drag"}}));
  const json& c1 = s.variants[1].doc["components"][3];
  EXPECT_EQ(c1["params"], json::object());  // a swap without params has none
  EXPECT_EQ(c1["every"], json({{"steps", 2}}));
  EXPECT_EQ(c1["id"], "fluid");
}

TEST(SweepExpand, ParamAxisSetsOneParamAndArraysJoinWithX) {
  json sw = {{"axes", {{{"name", "cells"}, {"component", "fluid"}, {"param", "cells"}, {"values", {{2, 2, 2}, {8, 4, 2}}}},
                       {{"name", "sf"}, {"component", "drag"}, {"param", "switch_fraction"}, {"values", {0.5}},
                        {"labels", {"half"}}}}}};
  Sweep s = expand_sweep(with_sweep(sw));
  ASSERT_EQ(s.variants.size(), 2u);
  EXPECT_EQ(s.variants[1].label, "cells=8x4x2,sf=half");
  EXPECT_EQ(s.variants[1].doc["components"][3]["params"]["cells"], json({8, 4, 2}));
  EXPECT_EQ(s.variants[1].doc["components"][3]["params"]["correctors"], 2);  // others kept
  EXPECT_EQ(s.variants[1].doc["components"][2]["params"]["switch_fraction"], 0.5);
}

TEST(SweepExpand, FolderNamesKeepOnlySafeCharacters) {
  EXPECT_EQ(sanitize_label("cells=4^3,dt=0.1 s/x"), "cells=4-3-dt=0.1-s-x");
}

TEST(SweepExpand, ReferenceNamesOneVariantByLabels) {
  json sw = two_by_three();
  sw["reference"] = {{"fluid", "piso_compressible"}, {"dt", "0.25"}};
  EXPECT_EQ(expand_sweep(with_sweep(sw)).reference_label, "fluid=piso_compressible,dt=0.25");
  sw["reference"] = {{"fluid", "piso_compressible"}, {"dt", "0.3"}};
  EXPECT_NE(joined(messages_of(with_sweep(sw))).find("/sweep/reference: no variant"), std::string::npos);
  sw["reference"] = {{"fluid", "piso_compressible"}};
  EXPECT_NE(joined(messages_of(with_sweep(sw))).find("/sweep/reference: axis 'dt' has no label"), std::string::npos);
}

TEST(SweepExpand, BadAxesAreReportedAtTheirPlaceInTheSweepBlock) {
  json sw = {{"axes",
              {{{"name", "a"}, {"pointer", "/dem/dt"}, {"component", "fluid"}, {"values", {1}}},
               {{"name", "b"}, {"component", "nope"}, {"values", {1}}},
               {{"name", "c"}, {"pointer", "/nothere/x"}, {"values", {1, 2}}},
               {{"name", "d"}, {"component", "fluid"}, {"values", {{{"plugin", "fluid/x"}, {"id", "y"}}, 3}}},
               {{"name", "e"}, {"pointer", "/dem/dt"}, {"values", {1, 2}}, {"labels", {"x"}}},
               {{"name", "f"}, {"pointer", "/dem/dt"}, {"values", json::array()}},
               {{"name", "g"}, {"component", "drag"}, {"values", {{{"plugin", "drag/ergun"}}, {{"plugin", "drag/ergun"}}}}}}}};
  const std::string m = joined(messages_of(with_sweep(sw)));
  for (const char* part : {"/sweep/axes/0: give exactly one of pointer", "/sweep/axes/1/component: no component has id 'nope'",
                           "/sweep/axes/3/values/0/id: a swap keeps the component's id",
                           "/sweep/axes/3/values/1: a component swap takes an object",
                           "/sweep/axes/4/labels: expected 2 non-empty strings", "/sweep/axes/5/values: expected a non-empty array",
                           "/sweep/axes/6/values/1: label 'ergun' appears twice"})
    EXPECT_NE(m.find(part), std::string::npos) << part << " not in\n" << m;
  // the pointer's parent is checked when the values are applied (after the structure is good)
  json ptr = {{"axes", {{{"name", "c"}, {"pointer", "/nothere/x"}, {"values", {1, 2}}}}}};
  const std::string pm = joined(messages_of(with_sweep(ptr)));
  EXPECT_NE(pm.find("/sweep/axes/0/values/0: /nothere does not exist in the document"), std::string::npos) << pm;
}

TEST(SweepResolve, VariantProblemsNameTheAxisValueOrTheVariant) {
  json sw = {{"axes",
              {{{"name", "fluid"}, {"component", "fluid"},
                {"values", {{{"plugin", "fluid/cvode_compressible"}, {"params", {{"cells", {3, 3, 3}}, {"rtol", -1}}}},
                            {{"plugin", "fluid/piso_compressible"}, {"params", {{"cells", {4, 4, 4}}}}}}}},
               {{"name", "dt"}, {"pointer", "/dem/dt"}, {"values", {1e-6, -1}}}}}};
  const std::string file = temp_doc(with_sweep(sw));
  std::string m;
  try {
    resolve_sweep(file, {}, plugins());
  } catch (const InputError& e) {
    m = joined(e.messages);
  }
  EXPECT_NE(m.find(file + ": /sweep/axes/0/values/0/params/rtol:"), std::string::npos) << m;
  EXPECT_NE(m.find(file + ": /sweep/axes/1/values/1:"), std::string::npos) << m;
  EXPECT_EQ(m.find("[variant"), std::string::npos) << m;
  // a problem outside the changed places: the variant is named
  json rename = {{"axes", {{{"name", "id"}, {"pointer", "/components/1/id"}, {"values", {"hertz", "hertz2"}}}}}};
  const std::string file2 = temp_doc(with_sweep(rename));
  m.clear();
  try {
    resolve_sweep(file2, {}, plugins());
  } catch (const InputError& e) {
    m = joined(e.messages);
  }
  EXPECT_NE(m.find(file2 + " [variant id=hertz2]: /stages/0/components/1: no component has id 'hertz'"), std::string::npos)
      << m;
}

TEST(SweepResolve, AGoodSweepValidatesEveryVariant) {
  const std::string file = temp_doc(with_sweep(two_by_three()));
  Sweep s = resolve_sweep(file, {"/sweep/axes/1/values=[0.1]"}, plugins());
  EXPECT_EQ(s.variants.size(), 2u);  // --set applies before the expansion
  EXPECT_EQ(s.variants[0].doc_hash, sweep_doc_hash(s.variants[0].doc));
  EXPECT_NE(s.variants[0].doc_hash, s.variants[1].doc_hash);
}

TEST(SweepResolve, TheExpansionExplainsWhatTheSchemaOnlyRefuses) {
  // Both pointer and component: the schema's oneOf says only "does not match the layout".
  json sw = {{"axes", {{{"name", "a"}, {"pointer", "/dem/dt"}, {"component", "fluid"}, {"values", {1e-6}}}}}};
  const std::string file = temp_doc(with_sweep(sw));
  std::string m;
  try {
    resolve_sweep(file, {}, plugins());
  } catch (const InputError& e) {
    m = joined(e.messages);
  }
  EXPECT_NE(m.find(file + ": /sweep/axes/0: give exactly one of pointer"), std::string::npos) << m;
  EXPECT_EQ(m.find("does not match the layout"), std::string::npos) << m;
}
