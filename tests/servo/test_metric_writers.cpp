// One writer per metric (docs/results.md, "Metrics: one writer each"): for every stage of
// every shipped experiment (apps/experiments/*.json), the stage's servos, fluids and sinks
// are built on the rig's consolidated sample and each hook the scheduler calls (stage_begin,
// then one step's advance / control / every_step) runs on an emptied metric map: the keys
// that appear are what that component writes. No key may come from two components of a
// stage. The scheduler's own metrics (time, step, ...) and the contact models (which write
// none) are not part of the probe.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "rig.hpp"

using namespace grainlab;
namespace fs = std::filesystem;

namespace {

bool probed(const std::string& plugin) {
  return plugin.rfind("contact/", 0) != 0 && plugin.rfind("generator/", 0) != 0;
}

// The metrics of `stage` that two or more of its components write, one line each.
std::vector<std::string> shared_writes(const json& doc, const json& stage, const std::string& where) {
  std::map<std::string, const json*> by_id;
  for (const auto& c : doc.at("components")) by_id[c.at("id").get<std::string>()] = &c;
  const rig::Consolidated& cons = rig::consolidated();
  SimState s = cons.state;
  rig::Runner r(s, {rig::hertz()}, &cons.history);
  r.run(nullptr, nullptr, 1, [] { return false; }, [] {});  // fresh contact batches
  std::vector<std::unique_ptr<Component>> owned;
  std::vector<std::pair<std::string, Component*>> comps;  // (id, instance), graph order
  auto build = [&](const json& node) -> Component* {
    const std::string plugin = node.at("plugin").get<std::string>();
    if (plugin.rfind("contact/", 0) == 0) return rig::hertz();
    std::map<std::string, Component*> uses;
    const json roles = node.value("uses", json::object());
    for (auto it = roles.begin(); it != roles.end(); ++it) {
      const json& target = *by_id.at(it.value().get<std::string>());
      const std::string tp = target.at("plugin").get<std::string>();
      if (tp.rfind("contact/", 0) == 0) {
        uses[it.key()] = rig::hertz();
      } else {
        owned.push_back(rig::make(tp, target.value("params", json::object()), s));
        uses[it.key()] = owned.back().get();
      }
    }
    json params = node.value("params", json::object());
    // A field solver's mesh sized for its own sample would have cells smaller than the rig's
    // grains; which metrics it writes does not depend on the mesh.
    if (params.contains("cells")) params["cells"] = {2, 2, 2};
    owned.push_back(rig::make(plugin, params, s, uses));
    return owned.back().get();
  };
  for (const auto& c : doc.at("components")) {
    const std::string id = c.at("id").get<std::string>();
    const auto ids = stage.at("components").get<std::vector<std::string>>();
    if (std::find(ids.begin(), ids.end(), id) == ids.end() || !probed(c.at("plugin"))) continue;
    comps.emplace_back(id, build(c));
  }
  for (auto& [id, c] : comps)
    if (auto* f = dynamic_cast<FluidSolver*>(c)) s.fluid = f;
  std::map<std::string, std::set<std::string>> writers;  // metric -> component ids
  auto probe = [&](const std::string& id, auto&& call) {
    const auto kept = s.metrics;
    s.metrics.clear();
    call();
    for (const auto& [k, v] : s.metrics) writers[k].insert(id);
    for (const auto& [k, v] : kept) s.metrics.emplace(k, v);
  };
  s.stage = stage.at("name").get<std::string>();
  s.stage_step = 0;
  for (auto& [id, c] : comps) probe(id, [&] { c->stage_begin(s); });
  for (auto& [id, c] : comps)
    if (auto* f = dynamic_cast<FluidSolver*>(c)) probe(id, [&] { f->advance(s, s.dt); });
  for (auto& [id, c] : comps)
    if (auto* sv = dynamic_cast<Servo*>(c)) probe(id, [&] { sv->control(s, StressReader(s)); });
  for (auto& [id, c] : comps)
    if (auto* sk = dynamic_cast<Sink*>(c)) probe(id, [&] { sk->every_step(s); });
  std::vector<std::string> out;
  for (const auto& [k, ids] : writers) {
    if (ids.size() < 2) continue;
    std::string line = where + ": metric '" + k + "' written by";
    for (const auto& i : ids) line += " " + i;
    out.push_back(line);
  }
  for (auto& [id, c] : comps) c->stage_end(s);
  return out;
}

}  // namespace

TEST(MetricWriters, EveryShippedExperimentHasOneWriterPerMetric) {
  // Stages with the same plugins (e.g. the 30 undrained files) are probed once.
  std::set<std::vector<std::string>> seen;
  int probed_stages = 0;
  for (const auto& e : fs::directory_iterator(fs::path(GRAINLAB_SOURCE_DIR) / "apps/experiments")) {
    if (e.path().extension() != ".json") continue;
    std::ifstream in(e.path());
    const json doc = json::parse(in);
    for (const auto& st : doc.at("stages")) {
      std::vector<std::string> plugins;
      for (const auto& id : st.at("components"))
        for (const auto& c : doc.at("components"))
          if (c.at("id") == id && probed(c.at("plugin"))) plugins.push_back(c.at("plugin"));
      if (plugins.size() < 2 || !seen.insert(plugins).second) continue;
      ++probed_stages;
      for (const auto& line : shared_writes(doc, st, e.path().filename().string() + " stage '" +
                                                           st.at("name").get<std::string>() + "'"))
        ADD_FAILURE() << line;
    }
  }
  std::printf("  %d distinct stages probed\n", probed_stages);
  EXPECT_GE(probed_stages, 4);  // consolidation + macro; drained and undrained shears
}

TEST(MetricWriters, TheProbeSeesASecondWriter) {
  // The probe itself catches a second writer: a document built here puts two fluids in one
  // stage (both write u).
  const json doc = json::parse(R"({
    "components": [
      {"id": "a", "plugin": "fluid/lumped_undrained"},
      {"id": "b", "plugin": "fluid/lumped_undrained"}],
    "stages": [{"name": "s", "components": ["a", "b"]}]})");
  const auto lines = shared_writes(doc, doc.at("stages")[0], "two fluids");
  bool u_caught = false;
  for (const auto& l : lines) {
    std::printf("  %s\n", l.c_str());
    u_caught |= l.find("metric 'u' written by a b") != std::string::npos;
  }
  EXPECT_TRUE(u_caught);
}
