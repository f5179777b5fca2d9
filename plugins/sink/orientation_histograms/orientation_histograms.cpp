// sink/orientation_histograms: the three 18 x 36 distributions of the paper's Figs. 14-16
// (contact-normal density E(Omega), mean normal force, mean tangential force per bin) at
// chosen states: given axial strains, stage ends, and the peak of a metric (q).
// Writes /histograms/<label>/{normals,mean_fn,mean_ft} with attributes. Math:
// plugins/sink/_micromech (sphere_bins.hpp).
//
// Stage ends: Sink::stage_end gets no Recorder, so the histogram of the stage-end state is
// written through the Recorder last passed to observe() (the run's results file, which
// lives for the whole run); if observe() has not run yet, it is written at the next one.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

#include "grainlab/component.hpp"
#include "grainlab/micromech/gather.hpp"
#include "grainlab/micromech/sphere_bins.hpp"
#include "grainlab/plugin.hpp"

namespace {

using namespace grainlab;
using namespace grainlab::micromech;

// One histogram set with the state it came from.
struct Snapshot {
  OrientationHistograms h;
  double axial_strain = 0, time = 0, metric = 0;
  std::int64_t step = 0;
  std::size_t contacts = 0;
  std::string stage;
};

json to_json(const Snapshot& s) {
  return {{"normals", s.h.normals}, {"mean_fn", s.h.mean_fn}, {"mean_ft", s.h.mean_ft},
          {"axial_strain", s.axial_strain}, {"time", s.time}, {"metric", s.metric},
          {"step", s.step}, {"contacts", s.contacts}, {"stage", s.stage}};
}

// NaN (empty bins) does not survive JSON: it is written as null and read back as NaN.
std::vector<double> nan_vector(const json& j) {
  std::vector<double> v;
  for (const auto& x : j) v.push_back(x.is_number() ? x.get<double>() : std::nan(""));
  return v;
}

Snapshot from_json(const json& j) {
  Snapshot s;
  s.h.normals = nan_vector(j.at("normals"));
  s.h.mean_fn = nan_vector(j.at("mean_fn"));
  s.h.mean_ft = nan_vector(j.at("mean_ft"));
  s.axial_strain = j.at("axial_strain");
  s.time = j.at("time");
  s.metric = j.at("metric");
  s.step = j.at("step");
  s.contacts = j.at("contacts");
  s.stage = j.at("stage");
  return s;
}

class OrientationHistogramsSink : public Sink {
 public:
  void setup(Setup& s) override {
    const Params& p = s.params;
    axis_name_ = p.str("polar_axis");
    bins_.emplace(axis_from_name(p, "polar_axis"));
    at_ = p.nums("at_strains");
    std::sort(at_.begin(), at_.end());
    at_stage_ends_ = p.flag("at_stage_ends");
    peak_ = p.flag("peak");
    peak_metric_ = p.str("peak_metric");
    peak_drop_ = p.num("peak_drop");
    log_ = s.log;
  }

  void observe(const SimState& s, Recorder& out) override {
    out_ = &out;
    if (pending_) {
      write(out, pending_label_, *pending_);
      pending_.reset();
    }
    const double eps = s.metric("axial_strain");
    std::optional<Snapshot> now;
    auto current = [&]() -> const Snapshot& {
      if (!now) now = take(s);
      return *now;
    };
    while (next_ < at_.size() && eps >= at_[next_]) {
      char label[64];
      std::snprintf(label, sizeof label, "strain_%g", at_[next_]);
      write(out, label, current());
      ++next_;
    }
    if (peak_) track_peak(s, out, current);
  }

  void stage_end(SimState& s) override {
    if (at_stage_ends_) {
      const std::string label = (s.stage.empty() ? std::string("stage") : s.stage) + "_end";
      if (out_) {
        write(*out_, label, take(s));
      } else {
        pending_ = take(s);
        pending_label_ = label;
      }
    }
    if (peak_ && best_ && !peak_written_ && out_) {
      write(*out_, "peak", *best_);
      peak_written_ = true;
    }
  }

  json save() const override {
    json j = {{"next", next_}, {"peak_written", peak_written_}, {"warned", warned_}};
    if (best_) j["best"] = to_json(*best_);
    return j;
  }

  void load(const json& j) override {
    next_ = j.value("next", std::size_t(0));
    peak_written_ = j.value("peak_written", false);
    warned_ = j.value("warned", false);
    if (j.contains("best")) best_ = from_json(j.at("best"));
  }

 private:
  Snapshot take(const SimState& s) const {
    const ContactSet pairs = gather_pairs(s);
    Snapshot snap;
    snap.h = histograms(*bins_, accumulate(*bins_, pairs));
    snap.axial_strain = s.metric("axial_strain");
    snap.time = s.time;
    snap.metric = s.metric(peak_metric_, std::nan(""));
    snap.step = s.step;
    snap.contacts = pairs.size();
    snap.stage = s.stage;
    return snap;
  }

  // The peak is kept in memory while the metric rises and written once it has fallen
  // peak_drop below its maximum (or at the stage end): one write per peak, not per step.
  template <class F>
  void track_peak(const SimState& s, Recorder& out, F&& current) {
    auto it = s.metrics.find(peak_metric_);
    if (it == s.metrics.end()) {
      if (!warned_ && log_)
        log_("sink/orientation_histograms: metric '" + peak_metric_ +
             "' is not published; no peak histogram");
      warned_ = true;
      return;
    }
    const double v = it->second;
    if (!best_ || v > best_->metric) {
      best_ = current();
      best_->metric = v;
      peak_written_ = false;
    } else if (!peak_written_ && v < best_->metric - peak_drop_ * std::abs(best_->metric)) {
      write(out, "peak", *best_);
      peak_written_ = true;
    }
  }

  void write(Recorder& out, const std::string& label, const Snapshot& snap) const {
    const std::string g = "/histograms/" + label;
    const std::vector<std::size_t> shape = {std::size_t(bins_->n_polar()),
                                            std::size_t(bins_->n_azimuth())};
    out.array(g + "/normals", snap.h.normals, shape);
    out.array(g + "/mean_fn", snap.h.mean_fn, shape);
    out.array(g + "/mean_ft", snap.h.mean_ft, shape);
    out.attribute(g, "axial_strain", snap.axial_strain);
    out.attribute(g, "time", snap.time);
    out.attribute(g, "step", double(snap.step));
    out.attribute(g, "contacts", double(snap.contacts));
    out.attribute(g, "stage", snap.stage);
    out.attribute(g, "polar_axis", axis_name_);
    out.attribute(g, "layout",
                  "[polar theta][azimuth phi], 10 x 10 degree bins; n1 = cos(theta) along "
                  "polar_axis; see docs/micromechanics.md");
    if (label == "peak") out.attribute(g, peak_metric_, snap.metric);
  }

  std::optional<SphereBins> bins_;
  std::string axis_name_;
  std::vector<double> at_;
  std::size_t next_ = 0;
  bool at_stage_ends_ = true, peak_ = true, peak_written_ = false, warned_ = false;
  std::string peak_metric_;
  double peak_drop_ = 0.02;
  std::optional<Snapshot> best_, pending_;
  std::string pending_label_;
  Recorder* out_ = nullptr;
  std::function<void(const std::string&)> log_;
};

PluginInfo info() {
  return make_plugin<OrientationHistogramsSink>(
      "sink/orientation_histograms", "1.0",
      "The 18 x 36 orientation distributions (contact-normal density E, mean normal force, "
      "mean tangential force magnitude per bin; symmetrised, particle pairs) at given axial "
      "strains, at stage ends and at the peak of a metric, written to "
      "/histograms/<label>/{normals,mean_fn,mean_ft}. See docs/micromechanics.md.",
      {common_params()[1],
       P("at_strains", ParamType::NumberArray, "1",
         "axial strains at which to record (the first observation at or past each)")
           .def(json::array()),
       P("at_stage_ends", ParamType::Bool, "", "record at every stage end (<stage>_end)")
           .def(true),
       P("peak", ParamType::Bool, "", "record the state where peak_metric is largest (peak)")
           .def(true),
       P("peak_metric", ParamType::String, "", "metric whose maximum marks the peak").def("q"),
       P("peak_drop", ParamType::Number, "1",
         "relative fall below the maximum after which the peak is written")
           .def(0.02).min(0)});
}

}  // namespace

GRAINLAB_PLUGIN(info)
