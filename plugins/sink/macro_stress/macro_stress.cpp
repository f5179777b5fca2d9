// sink/macro_stress: the macro response of a cell test as the time series /series/macro
// (columns: macro_measures.cpp, docs/results.md), plus cheap metrics (I_uf, coordination,
// void_ratio and their interior values) every metrics_every steps for end conditions. Warns through the run log when
// I_uf stays above iuf_warn for more than warn_fraction of a stage's records (the shear is
// then not quasi-static: lower the strain rate / inertial number).
#include <algorithm>
#include <sstream>

#include "grainlab/cell_test/interior.hpp"
#include "grainlab/cell_test/quasi_static.hpp"
#include "grainlab/errors.hpp"
#include "grainlab/plugin.hpp"
#include "macro_measures.hpp"

namespace grainlab::macro {

class MacroStress final : public Sink {
 public:
  void setup(Setup& su) override {
    pointer_ = su.pointer;
    log_ = su.log;
    axes_ = cell_test::parse_axes(su.params);
    iuf_warn_ = su.params.num("iuf_warn");
    warn_fraction_ = su.params.num("warn_fraction");
    metrics_every_ = su.params.integer("metrics_every");
    margin_d50_ = su.params.num("interior_margin");
    // Stage names where the I_uf warning applies (comma-separated; empty = all stages).
    const std::string list = su.params.str("warn_stages");
    for (std::size_t a = 0; a <= list.size();) {
      const std::size_t b = std::min(list.find(',', a), list.size());
      if (b > a) warn_stages_.push_back(list.substr(a, b - a));
      a = b + 1;
    }
  }

  void stage_begin(SimState& s) override {
    cell_test::require_cell(s, "sink/macro_stress (" + pointer_ + ")");
    const bool keep = resumed_ && active_ && stage_ == s.stage;  // a mid-stage checkpoint
    if (!keep) {
      ref_.capture(s.walls);
      records_ = over_ = 0;
      warned_ = false;
    }
    resumed_ = false;
    active_ = true;
    stage_ = s.stage;
    // The grain scale of the stage's start, kept on a resume inside it: summed again in the
    // checkpoint's particle order (the spatial sort reorders them) it differs in the last bits.
    if (keep && g_.d50 > 0) return;
    g_.d50 = cell_test::mass_median_diameter(s.particles);
    g_.rho = cell_test::grain_density(s.particles);
    g_.v_solid = s.particles.solid_volume();
    g_.interior_margin = margin_d50_ * g_.d50;
  }

  void every_step(SimState& s) override {
    if (s.stage_step % metrics_every_ != 0) return;
    s.metrics["I_uf"] = cell_test::unbalanced_force_index(s);
    s.metrics["coordination"] = coordination(s).z;
    s.metrics["void_ratio"] = cell_test::void_ratio(s.walls, g_.v_solid);
    const cell_test::InteriorState in = cell_test::interior_state(s, g_.interior_margin);
    s.metrics["void_ratio_interior"] = in.void_ratio;
    s.metrics["porosity_interior"] = in.porosity;
    s.metrics["coordination_interior"] = in.coordination;
  }

  void observe(const SimState& s, Recorder& out) override {
    const double iuf = cell_test::unbalanced_force_index(s);
    out.row("macro", macro_row(s, axes_, ref_, g_, iuf));
    ++records_;
    if (iuf > iuf_warn_) ++over_;
    if (!warns_in(s.stage)) return;
    if (!warned_ && records_ >= 20 && double(over_) > warn_fraction_ * double(records_)) {
      warned_ = true;
      if (log_) log_(message(s));
    }
  }

  void stage_end(SimState& s) override {
    if (warns_in(s.stage) && records_ > 0 && double(over_) > warn_fraction_ * double(records_) && log_)
      log_(message(s) + " (stage end)");
    active_ = false;
  }

  json save() const override {
    return {{"ref", ref_.save()}, {"records", records_}, {"over", over_}, {"warned", warned_},
            {"active", active_}, {"stage", stage_},
            {"grains", {g_.d50, g_.rho, g_.v_solid, g_.interior_margin}}};
  }
  void load(const json& j) override {
    if (j.empty()) return;
    ref_.load(j.at("ref"));
    records_ = j.at("records").get<long long>();
    over_ = j.at("over").get<long long>();
    warned_ = j.at("warned").get<bool>();
    active_ = j.at("active").get<bool>();
    stage_ = j.at("stage").get<std::string>();
    const auto g = j.value("grains", std::vector<double>{0, 0, 0, 0});
    if (g.size() == 4) g_ = {g[0], g[1], g[2], g[3]};
    resumed_ = true;
  }

 private:
  bool warns_in(const std::string& stage) const {
    return warn_stages_.empty() ||
           std::find(warn_stages_.begin(), warn_stages_.end(), stage) != warn_stages_.end();
  }
  std::string message(const SimState& s) const {
    std::ostringstream o;
    o << "WARNING: I_uf above " << iuf_warn_ << " in " << over_ << " of " << records_
      << " records of stage '" << s.stage << "' (more than " << warn_fraction_
      << "): not quasi-static; lower the strain rate or the inertial number";
    return o.str();
  }

  std::string pointer_, stage_;
  std::function<void(const std::string&)> log_;
  cell_test::TestAxes axes_;
  std::vector<std::string> warn_stages_;
  cell_test::CellReference ref_;
  GrainScale g_;
  double margin_d50_ = 1, iuf_warn_ = 0.01, warn_fraction_ = 0.1;
  long long metrics_every_ = 100, records_ = 0, over_ = 0;
  bool warned_ = false, active_ = false, resumed_ = false;
};

}  // namespace grainlab::macro

static grainlab::PluginInfo info() {
  using grainlab::P;
  using grainlab::ParamType;
  return grainlab::make_plugin<grainlab::macro::MacroStress>(
      "sink/macro_stress", "1.0",
      "Macro response of a six-wall cell test, series 'macro': strains (from the stage start), "
      "total wall stresses sigma_1..3 of the test directions, u, p', q, sin(phi'), b, void "
      "ratio, coordination (plain and mechanical), the interior's void ratio, porosity and "
      "coordination (the cell shrunk by interior_margin d50 on every side: without the looser "
      "grain layer at the walls; docs/servos.md), I_uf (Eq. 24), inertial number, and the "
      "Love-Weber stress (Eq. 39, particle pairs + wall contacts) with its principal values "
      "(lw_*). Publishes I_uf, coordination, void_ratio, void_ratio_interior, "
      "porosity_interior, coordination_interior every metrics_every steps; warns when "
      "I_uf > iuf_warn in more than warn_fraction of a stage's records.",
      {grainlab::cell_test::axes_param(),
       P("iuf_warn", ParamType::Number, "1", "quasi-static limit of I_uf").def(0.01).min(0, true),
       P("warn_fraction", ParamType::Number, "1",
         "fraction of a stage's records above iuf_warn that triggers the warning")
           .def(0.1).min(0).max(1),
       P("warn_stages", ParamType::String, "",
         "comma-separated stage names where the I_uf warning applies (empty = every stage; a "
         "loose sample compacting is never quasi-static)")
           .def(""),
       P("metrics_every", ParamType::Integer, "steps",
         "interval of the published metrics I_uf, coordination, void_ratio and the interior's "
         "(at most 10000: an end condition on a metric not published within 10000 steps is an input error)")
           .def(100).min(1).max(10000),
       P("interior_margin", ParamType::Number, "d50", "distance of the interior volume's faces "
         "inside the walls' faces").def(1.0).min(0)});
}
GRAINLAB_PLUGIN(info)
