// servo/isotropic_consolidation: brings a loose sample in a six-wall cell to a target mean
// total stress p and a target void ratio e0 (the paper's section 3; docs/paper.md, step 2).
//
// Approach (docs/servos.md): the three wall pairs are stress servos towards p (the law of
// stress_law.hpp; speed capped by a compaction rate from an inertial number). Each time the
// sample is in equilibrium at p (every axis within p_tol, I_uf below iuf_tol, for
// hold_checks consecutive checks) the void ratio is compared with e0 (e0_volume: by default
// the interior's, measured in the cell shrunk by interior_margin d50 on every side, which
// leaves out the looser grain layer at the walls; or the whole cell's): above it, the
// particles' sliding friction mu_s is lowered by mu_factor (the grains rearrange and the
// sample densifies under the same p; after the first step the next mu_s comes from an
// under-relaxed secant on e(mu_s), see next_mu) and the wait starts again; at or below e0 + e_tol, or
// with mu_s at mu_min, the sample is consolidated: the metric "consolidated" becomes 1 (end
// the stage with until {"metric": "consolidated", "above": 0.5}) and the e0 reached is
// logged. mu_s is restored at the stage end (the next stage's materials apply anyway).
#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "grainlab/cell_test/cell.hpp"
#include "grainlab/cell_test/interior.hpp"
#include "grainlab/cell_test/loading.hpp"
#include "grainlab/cell_test/quasi_static.hpp"
#include "grainlab/errors.hpp"
#include "grainlab/plugin.hpp"
#include "grainlab/servo/stress_law.hpp"

namespace grainlab::servo {

using namespace grainlab::cell_test;  // the cell's axes, strains and measures

class IsotropicConsolidation final : public Servo {
 public:
  void setup(Setup& su) override {
    const Params& p = su.params;
    pointer_ = su.pointer;
    log_ = su.log;
    p_ = p.num("p");
    e0_ = p.num("e0");
    e_tol_ = p.num("e_tol");
    p_tol_ = p.num("p_tol");
    iuf_tol_ = p.num("iuf_tol");
    law_.alpha = p.num("alpha");
    inertial_ = p.num("inertial_number");
    max_rate_param_ = p.num("max_strain_rate");
    mu_start_ = p.num("mu_start");
    mu_factor_ = p.num("mu_factor");
    mu_min_ = p.num("mu_min");
    check_every_ = p.integer("check_every");
    hold_checks_ = p.integer("hold_checks");
    restore_ = p.flag("restore_friction");
    interior_e0_ = p.str("e0_volume") == "interior";
    margin_d50_ = p.num("interior_margin");
    axes_ = parse_axes(p);
    for (const char* role : {"contact", "contact_1", "contact_2", "rolling"}) {
      Component* c = su.use ? su.use(role) : nullptr;
      if (!c) continue;
      auto* m = dynamic_cast<ContactModel*>(c);
      if (!m)
        throw InputError(pointer_ + "/uses/" + role + ": not a contact model; the servo "
                         "re-tabulates contact models after lowering mu_s");
      models_.push_back(m);
    }
    if (e0_ > 0 && mu_factor_ < 1 && models_.empty())
      throw InputError(pointer_ + "/uses/contact: a target e0 is reached by lowering mu_s, "
                       "which needs the contact model: add \"uses\": {\"contact\": \"<id>\"}");
    if (mu_start_ >= 0 && mu_start_ < mu_min_)
      throw InputError(pointer_ + "/params/mu_start: below mu_min (" + std::to_string(mu_min_) + ")");
  }

  void stage_begin(SimState& s) override {
    require_cell(s, "servo/isotropic_consolidation (" + pointer_ + ")");
    // Resumed inside this stage: its start's solid volume, margin and rate cap are kept
    // (summed again in the checkpoint's particle order they differ in the last bits).
    const bool keep = resumed_ && active_ && stage_ == s.stage && v_solid_ > 0;
    active_ = true;
    stage_ = s.stage;
    if (!keep) {
      v_solid_ = s.particles.solid_volume();
      if (!(v_solid_ > 0))
        throw RunError(pointer_ + ": no particles to consolidate at the start of stage '" +
                       s.stage + "' (put a generator in this stage or an earlier one)");
      const double d50 = mass_median_diameter(s.particles);
      margin_ = margin_d50_ * d50;
      const double rho = grain_density(s.particles);
      max_rate_ = max_rate_param_ > 0 ? max_rate_param_
                                      : rate_for_inertial_number(inertial_, d50, rho, p_);
    }
    ref_.capture(s.walls);
    // The particle materials (walls keep theirs) and their mu_s at the stage start.
    std::vector<bool> used(s.materials.size(), false);
    for (auto m : s.particles.material) used.at(m) = true;
    orig_mu_.clear();
    for (std::size_t m = 0; m < used.size(); ++m)
      if (used[m]) orig_mu_[m] = s.materials.get(m, "mu_s");
    // It lowers the grains' own mu_s: a pair value between grain materials would hide that.
    for (auto [a, _] : orig_mu_)
      for (auto [b, __] : orig_mu_)
        if (const MaterialPair* p = s.materials.pair_setting(a, b, "mu_s"))
          throw InputError(p->pointer + "/mu_s: " + pointer_ +
                           " reaches e0 by lowering the grains' mu_s, which this pair value would override; "
                           "set mu_s on the material instead");
    if (!resumed_) {
      mu_ = mu_start_ >= 0 ? mu_start_ : orig_mu_.begin()->second;
      consolidated_ = false;
      hold_ = 0;
      mu_prev_ = e_prev_ = -1;
    }
    resumed_ = false;
    if (mu_start_ >= 0 || mu_ != orig_mu_.begin()->second) apply_friction(s, mu_);
    const InteriorState in = interior_state(s, margin_);
    std::ostringstream o;
    o << "target p = " << p_ << " Pa"
      << (e0_ > 0 ? ", e0 = " + std::to_string(e0_) + (interior_e0_ ? " (interior)" : " (cell)") : "")
      << "; compaction rate cap " << max_rate_ << " 1/s; e now " << void_ratio(s.walls, v_solid_)
      << " (cell), " << in.void_ratio << " (interior, " << margin_d50_ << " d50 inside the walls, "
      << in.particles << " particles), mu_s " << mu_;
    if (log_) log_(o.str());
    publish(s, StressReader(s));  // this stage's metrics before its end condition is checked
  }

  // The compaction's time scale: 1 % strain at its rate cap (the walls' fastest).
  std::vector<TimeScale> time_scales(const SimState&) const override {
    return loading_time_scale(max_rate_, "the compaction's strain-rate cap");
  }

  void stage_end(SimState& s) override {
    active_ = false;
    for (int a = 0; a < 3; ++a) set_axis_speed(s.walls, a, 0.0);
    if (restore_ && !orig_mu_.empty()) {
      for (auto [m, mu] : orig_mu_) s.materials.props[m]["mu_s"] = mu;
      for (ContactModel* c : models_) c->materials_changed(s.materials, s.walls);
    }
  }

  void control(SimState& s, const StressReader& stress) override {
    Walls& w = s.walls;
    k_.measure(s);
    for (int a = 0; a < 3; ++a) {
      const double v_max = 0.5 * max_rate_ * w.length(a);
      set_axis_speed(w, a, law_.speed(p_, stress.total(a), face_area(w, a), k_.axis(w, a), s.dt, v_max));
    }
    const double perr = publish(s, stress);
    if (!consolidated_ && s.stage_step % check_every_ == 0) check(s, perr);
    s.metrics["consolidated"] = consolidated_ ? 1.0 : 0.0;
  }

  json save() const override {
    return {{"mu", mu_}, {"consolidated", consolidated_}, {"hold", hold_}, {"mu_prev", mu_prev_},
            {"e_prev", e_prev_}, {"active", active_}, {"stage", stage_}, {"v_solid", v_solid_},
            {"margin", margin_}, {"max_rate", max_rate_}};
  }
  void load(const json& j) override {
    if (j.empty()) return;
    mu_ = j.at("mu").get<double>();
    consolidated_ = j.at("consolidated").get<bool>();
    hold_ = j.at("hold").get<long long>();
    mu_prev_ = j.value("mu_prev", -1.0);
    e_prev_ = j.value("e_prev", -1.0);
    active_ = j.value("active", false);
    stage_ = j.value("stage", std::string());
    v_solid_ = j.value("v_solid", 0.0);
    margin_ = j.value("margin", 0.0);
    max_rate_ = j.value("max_rate", 0.0);
    resumed_ = true;
  }

 private:
  // The stage's metrics; returns the largest relative stress error of the three axes.
  double publish(SimState& s, const StressReader& stress) {
    const Walls& w = s.walls;
    double perr = 0, p_tot = 0, p_eff = 0;
    for (int a = 0; a < 3; ++a) {
      const double sig = stress.total(a);
      p_tot += sig / 3;
      p_eff += stress.effective(a) / 3;
      perr = std::max(perr, std::abs(sig - p_) / p_);
    }
    auto& m = s.metrics;
    m["p_total"] = p_tot;
    m["p_eff"] = p_eff;
    m["servo_error_p"] = perr;
    m["volumetric_strain"] = ref_.volumetric(w);
    // Strains of the test directions since the stage start (sinks may record by strain).
    m["eps_1"] = m["axial_strain"] = ref_.strain(w, axes_[0]);
    m["eps_2"] = ref_.strain(w, axes_[1]);
    m["eps_3"] = ref_.strain(w, axes_[2]);
    m["mu_compact"] = mu_;
    m["consolidated"] = consolidated_ ? 1.0 : 0.0;
    return perr;
  }

  // The next mu_s: the full step mu * mu_factor at first; then an under-relaxed secant on
  // the last two equilibria (e against mu_s) aiming at e0, taking half the predicted change
  // (densification by lowering mu_s is strongly non-linear near jamming, and cannot be
  // undone), but never more than the full step nor less than a quarter of it.
  double next_mu(double e) const {
    double next = mu_ * mu_factor_;
    if (mu_prev_ > mu_ && e_prev_ > e) {
      const double slope = (e_prev_ - e) / (mu_prev_ - mu_);
      const double secant = mu_ - 0.5 * (e - e0_) / slope;
      const double smallest = mu_ * (1 - 0.25 * (1 - mu_factor_));
      next = std::clamp(secant, mu_ * mu_factor_, smallest);
    }
    return next < 0.005 ? mu_min_ : std::max(mu_min_, next);  // no endless tiny steps
  }

  void check(SimState& s, double perr) {
    // Measured here, not published: sink/macro_stress is the one writer of the metrics
    // I_uf, void_ratio and the interior's (docs/results.md, "Metrics").
    const double iuf = unbalanced_force_index(s);
    e_interior_ = interior_state(s, margin_).void_ratio;
    e_cell_ = void_ratio(s.walls, v_solid_);
    const double e = interior_e0_ ? e_interior_ : e_cell_;
    hold_ = (perr < p_tol_ && iuf < iuf_tol_) ? hold_ + 1 : 0;
    if (hold_ < hold_checks_) return;
    std::ostringstream o;
    if (e0_ <= 0 || e <= e0_ + e_tol_) {
      finish(s, e, iuf);
      return;
    }
    if (mu_factor_ < 1 && mu_ > mu_min_) {
      const double next = next_mu(e);
      o << "equilibrium at p with e = " << e << (interior_e0_ ? " (interior; cell " : " (cell; interior ")
        << (interior_e0_ ? e_cell_ : e_interior_) << ") > e0 + tol = " << e0_ + e_tol_
        << ": lowering mu_s " << mu_ << " -> " << next;
      if (log_) log_(o.str());
      mu_prev_ = mu_;
      e_prev_ = e;
      mu_ = next;
      apply_friction(s, mu_);
      hold_ = 0;
      return;
    }
    o << "WARNING: e0 = " << e0_ << " not reached: e = " << e
      << (interior_e0_ ? " (interior)" : " (cell)") << " with mu_s at mu_min = "
      << mu_min_ << " (a denser target needs a lower mu_min or a slower, frictionless compaction)";
    if (log_) log_(o.str());
    finish(s, e, iuf);
  }

  void finish(SimState& s, double e, double iuf) {
    consolidated_ = true;
    s.metrics["e0_reached"] = e;
    s.metrics["e0_reached_cell"] = e_cell_;
    s.metrics["e0_reached_interior"] = e_interior_;
    std::ostringstream o;
    o << "consolidated: e0 reached = " << e << (interior_e0_ ? " (interior)" : " (cell)")
      << (e0_ > 0 ? " (target " + std::to_string(e0_) + ")" : "") << "; e cell " << e_cell_
      << ", e interior " << e_interior_ << " (" << margin_d50_ << " d50 inside the walls)"
      << ", p = " << s.metrics["p_total"] << " Pa (target " << p_ << "), I_uf = " << iuf
      << ", mu_s during compaction " << mu_ << ", step " << s.stage_step;
    if (e0_ > 0 && e < e0_ - e_tol_)
      o << "; WARNING: denser than e0: compact with a higher mu_start";
    if (log_) log_(o.str());
  }

  void apply_friction(SimState& s, double mu) {
    for (auto [m, _] : orig_mu_) s.materials.props[m]["mu_s"] = mu;
    for (ContactModel* c : models_) c->materials_changed(s.materials, s.walls);
  }

  std::string pointer_;
  std::function<void(const std::string&)> log_;
  double p_ = 0, e0_ = 0, e_tol_ = 0, p_tol_ = 0, iuf_tol_ = 0, inertial_ = 0;
  double max_rate_param_ = 0, mu_start_ = -1, mu_factor_ = 1, mu_min_ = 0;
  long long check_every_ = 200, hold_checks_ = 3;
  bool restore_ = true, interior_e0_ = true;
  double margin_d50_ = 1, margin_ = 0, e_cell_ = 0, e_interior_ = 0;
  std::vector<ContactModel*> models_;
  TestAxes axes_;
  StressLaw law_;
  WallStiffness k_;
  CellReference ref_;
  std::map<std::size_t, double> orig_mu_;
  double v_solid_ = 0, max_rate_ = 0, mu_ = 0;
  double mu_prev_ = -1, e_prev_ = -1;  // the previous equilibrium (secant step)
  bool consolidated_ = false, resumed_ = false, active_ = false;
  std::string stage_;  // the stage it began last (a resume inside it keeps its start values)
  long long hold_ = 0;
};

}  // namespace grainlab::servo

static grainlab::PluginInfo info() {
  using grainlab::P;
  using grainlab::ParamType;
  return grainlab::make_plugin<grainlab::servo::IsotropicConsolidation>(
      "servo/isotropic_consolidation", "1.0",
      "Isotropic consolidation in a six-wall cell to a mean total stress p (each axis a "
      "stress servo, v = alpha (p - sigma) A / (sum kn dt), capped by a compaction rate) and a "
      "void ratio e0, reached by lowering the particles' mu_s stepwise whenever the sample is "
      "in equilibrium at p above e0 (uses: contact = the contact model(s) to re-tabulate; "
      "roles contact, contact_1, contact_2, rolling). Publishes p_total, p_eff, "
      "servo_error_p, volumetric_strain, axial_strain and eps_1..3 (from the stage start, "
      "directions as axes), mu_compact, consolidated (0/1), e0_reached (the measure e0_volume "
      "chose), e0_reached_cell, e0_reached_interior; the interior volume is the cell shrunk by "
      "interior_margin d50 on every side, solid volume counted exactly per sphere "
      "(docs/servos.md). I_uf and the void ratios are measured at checks, not published "
      "(sink/macro_stress publishes them; u is the fluid's).",
      {grainlab::cell_test::axes_param(),
       P("p", ParamType::Number, "Pa", "target mean total stress (drained: p')").min(0, true),
       P("e0", ParamType::Number, "1", "target void ratio; 0 = none (stop at p)").def(0.0).min(0),
       P("e0_volume", ParamType::String, "", "which void ratio is compared with e0: interior = "
         "in the cell shrunk by interior_margin on every side (the sand's, without the looser "
         "grain layer at the walls), cell = between the walls' faces")
           .def("interior").choices({"interior", "cell"}),
       P("interior_margin", ParamType::Number, "d50", "distance of the interior volume's faces "
         "inside the walls' faces").def(1.0).min(0),
       P("e_tol", ParamType::Number, "1", "accepted void ratio above e0").def(0.005).min(0),
       P("p_tol", ParamType::Number, "1", "accepted relative stress error on every axis")
           .def(0.01).min(0, true),
       P("iuf_tol", ParamType::Number, "1", "unbalanced force index below which the sample is "
         "in equilibrium").def(0.01).min(0, true),
       P("alpha", ParamType::Number, "1", "servo gain: fraction of the stress error removed "
         "per step against a rigid assembly (docs/servos.md)").def(0.1).min(0, true).max(1),
       P("inertial_number", ParamType::Number, "1", "compaction rate cap from "
         "I = rate d50 sqrt(rho/p)").def(1e-3).min(0, true).max(0.1),
       P("max_strain_rate", ParamType::Number, "1/s", "compaction rate cap; 0 = from "
         "inertial_number").def(0.0).min(0),
       P("mu_start", ParamType::Number, "1", "particle mu_s at the stage start; -1 = the "
         "stage's material value").def(-1.0).min(-1),
       P("mu_factor", ParamType::Number, "1", "mu_s multiplier per step towards e0; 1 = never "
         "lower").def(0.7).min(0, true).max(1),
       P("mu_min", ParamType::Number, "1", "lowest mu_s used").def(0.0).min(0),
       P("check_every", ParamType::Integer, "steps", "interval of the equilibrium check")
           .def(200).min(1),
       P("hold_checks", ParamType::Integer, "1", "consecutive passed checks for equilibrium")
           .def(3).min(1),
       P("restore_friction", ParamType::Bool, "", "restore the particles' mu_s at the stage "
         "end").def(true)});
}
GRAINLAB_PLUGIN(info)
