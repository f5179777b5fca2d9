// sink/time_series: any published metrics recorded at the sink's interval into
// /series/<group> (LIGGGHTS' thermo / fix print for grainlab's metrics), in any scene: no
// cell or servo needed. Names are listed as given; a name ending in '*' takes every metric
// with that prefix (wall_force_*), the matches fixed at the first record. A metric not
// published at a record is NaN there; one that no record of the stage saw is named in a
// warning at the stage's end.
#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <sstream>

#include "grainlab/component.hpp"
#include "grainlab/errors.hpp"
#include "grainlab/plugin.hpp"

namespace {

using namespace grainlab;

class TimeSeries : public Sink {
 public:
  void setup(Setup& s) override {
    ptr_ = s.params.pointer();
    group_ = s.params.str("group");
    log_ = s.log;
    std::stringstream ss(s.params.str("metrics"));
    for (std::string name; std::getline(ss, name, ',');) {
      name.erase(0, name.find_first_not_of(" \t"));
      name.erase(name.find_last_not_of(" \t") + 1);
      if (name.empty() || name == "*")
        throw InputError(ptr_ + "/metrics: an empty name (or a lone '*') in '" + s.params.str("metrics") +
                         "'; list metric names separated by commas, e.g. \"kinetic_energy, wall_force_*\"");
      patterns_.push_back(name);
    }
    if (group_.empty() || group_.find(',') != std::string::npos)
      throw InputError(ptr_ + "/group: a series group name, without commas");
  }

  void observe(const SimState& s, Recorder& out) override {
    if (columns_.empty()) columns_ = expand(s);
    std::vector<std::pair<std::string, double>> row{
        {"step", double(s.step)}, {"time", s.time}, {"stage_index", s.metric("stage_index")}};
    for (const auto& c : columns_) {
      auto it = s.metrics.find(c);
      const bool have = it != s.metrics.end();
      if (have) seen_.insert(c);
      row.emplace_back(c, have ? it->second : std::numeric_limits<double>::quiet_NaN());
    }
    out.row(group_, row);
  }

  void stage_end(SimState&) override {
    std::string never;
    for (const auto& c : columns_)
      if (!seen_.count(c)) never += (never.empty() ? "" : ", ") + c;
    if (!never.empty() && log_)
      log_("warning: no record of this stage saw " + never + " (recorded as NaN; docs/results.md lists the metrics)");
    seen_.clear();
  }

  // A run resumed inside a stage records the same columns (a prefix's matches were fixed at
  // the first record) and still knows which of them the stage has seen.
  json save() const override { return {{"columns", columns_}, {"seen", seen_}}; }
  void load(const json& j) override {
    columns_ = j.value("columns", std::vector<std::string>{});
    seen_ = j.value("seen", std::set<std::string>{});
  }

 private:
  std::vector<std::string> expand(const SimState& s) const {
    std::vector<std::string> cols;
    for (const auto& p : patterns_) {
      if (p.back() != '*') {
        cols.push_back(p);
        continue;
      }
      const std::string prefix = p.substr(0, p.size() - 1);
      std::vector<std::string> match;
      for (const auto& kv : s.metrics)
        if (kv.first.rfind(prefix, 0) == 0) match.push_back(kv.first);
      std::sort(match.begin(), match.end());
      if (match.empty())
        throw InputError(ptr_ + "/metrics: '" + p + "' matches no published metric at the first record");
      cols.insert(cols.end(), match.begin(), match.end());
    }
    std::vector<std::string> unique;
    for (auto& c : cols)
      if (std::find(unique.begin(), unique.end(), c) == unique.end()) unique.push_back(c);
    return unique;
  }

  std::string ptr_, group_;
  std::vector<std::string> patterns_, columns_;
  std::set<std::string> seen_;
  std::function<void(const std::string&)> log_;
};

PluginInfo info() {
  return make_plugin<TimeSeries>(
      "sink/time_series", "1.0",
      "Any published metrics (kinetic_energy, max_overlap_fraction, contacts, wall_force_<wall>_<x|y|z>, "
      "wall_impulse_*, wall_contacts_<wall>, a servo's or a fluid's: docs/metrics.md) recorded at the sink's `every` into "
      "/series/<group>, with step, time and stage_index; in any scene. A name ending in '*' takes every metric "
      "with that prefix.",
      {P("metrics", ParamType::String, "",
         "metric names separated by commas; a trailing '*' matches a prefix (e.g. \"kinetic_energy, wall_force_*\")"),
       P("group", ParamType::String, "", "the series group in results.h5").def("time_series")});
}

}  // namespace

GRAINLAB_PLUGIN(info)
