#include "grainlab/servo/mixed_shear.hpp"

#include <cmath>
#include <sstream>

#include "grainlab/errors.hpp"
#include "grainlab/servo/quasi_static.hpp"

namespace grainlab::servo {

std::vector<ParamDecl> mixed_shear_params() {
  return {
      axes_param(),
      P("b", ParamType::Number, "1", "intermediate principal stress ratio (s2 - s3)/(s1 - s3)")
          .def(0.0).min(0).max(1),
      P("strain_rate", ParamType::Number, "1/s",
        "engineering strain rate of direction 1 (compression); 0 = derived from "
        "inertial_number at the stage start")
          .def(0.0).min(0),
      P("inertial_number", ParamType::Number, "1",
        "target inertial number I = rate d50 sqrt(rho/p') used when strain_rate is 0 "
        "(quasi-static: well below 1e-3)")
          .def(2.5e-4).min(0, true).max(0.1),
      P("alpha", ParamType::Number, "1",
        "servo gain: the fraction of the stress error one step would remove against a "
        "rigid assembly (docs/servos.md); 0.25 made constant_p oscillate on a 400-sphere "
        "sample")
          .def(0.1).min(0, true).max(1),
      P("speed_factor", ParamType::Number, "1",
        "lateral wall speed cap, in units of direction 1's wall speed")
          .def(10.0).min(0, true),
  };
}

void MixedShearServo::setup(Setup& su) {
  pointer_ = su.pointer;
  log_ = su.log;
  axes_ = parse_axes(su.params);
  b_ = su.params.num("b");
  rate_param_ = su.params.num("strain_rate");
  inertial_param_ = su.params.num("inertial_number");
  law_.alpha = su.params.num("alpha");
  speed_factor_ = su.params.num("speed_factor");
}

void MixedShearServo::stage_begin(SimState& s) {
  require_cell(s, name());
  v_solid_ = s.particles.solid_volume();
  d50_ = mass_median_diameter(s.particles);
  rho_ = grain_density(s.particles);
  std::array<double, 3> sig{};
  const StressReader rd(s);
  for (int k = 0; k < 3; ++k) sig[k] = rd.total(axes_[k]);
  const bool keep = resumed_ && active_ && stage_ == s.stage;  // mid-stage checkpoint
  resumed_ = false;
  if (!keep) {
    ref_.capture(s.walls);
    if (rate_param_ > 0) {
      rate_ = rate_param_;
    } else {
      double p_eff = 0;
      for (int a = 0; a < 3; ++a) p_eff += rd.effective(a) / 3;
      if (!(p_eff > 0))
        throw RunError(pointer_ + "/params/strain_rate: 0 asks for a rate from the inertial "
                       "number, but the sample carries no stress at the start of stage '" +
                       s.stage + "' (p' = " + std::to_string(p_eff) +
                       " Pa); consolidate first or give strain_rate > 0");
      rate_ = rate_for_inertial_number(inertial_param_, d50_, rho_, p_eff);
      std::ostringstream o;
      o << "strain rate " << rate_ << " 1/s from I = " << inertial_param_ << " (d50 = " << d50_
        << " m, rho = " << rho_ << " kg/m^3, p' = " << p_eff << " Pa)";
      if (log_) log_(o.str());
    }
  }
  active_ = true;
  stage_ = s.stage;
  begin(sig, keep);
  // Direction 1 moves from the first step on (control() runs after each step), and the
  // metrics are this stage's before its end condition is first checked.
  set_axis_speed(s.walls, axes_[0], 0.5 * rate_ * ref_.L0[axes_[0]]);
  publish_metrics(s, rd);
}

void MixedShearServo::stage_end(SimState& s) {
  for (int a = 0; a < 3; ++a) set_axis_speed(s.walls, a, 0.0);
  active_ = false;
}

void MixedShearServo::control(SimState& s, const StressReader& stress) {
  Walls& w = s.walls;
  std::array<double, 3> sig{};
  for (int k = 0; k < 3; ++k) sig[k] = stress.total(axes_[k]);
  // Direction 1: constant engineering rate (wall speed from the reference length).
  const double v1 = 0.5 * rate_ * ref_.L0[axes_[0]];
  set_axis_speed(w, axes_[0], v1);
  // Directions 2, 3: stress-controlled towards the subclass' total-stress targets.
  const auto tgt = lateral_targets(sig);
  k_.measure(s);
  const double v_max = speed_factor_ * v1;
  for (int k = 1; k < 3; ++k) {
    const int ax = axes_[k];
    set_axis_speed(w, ax, law_.speed(tgt[k - 1], sig[k], face_area(w, ax), k_.axis(w, ax), s.dt, v_max));
  }
  publish_metrics(s, stress);
}

void MixedShearServo::publish_metrics(SimState& s, const StressReader& stress) {
  const Walls& w = s.walls;
  std::array<double, 3> sig{}, eff{};
  for (int k = 0; k < 3; ++k) {
    sig[k] = stress.total(axes_[k]);
    eff[k] = stress.effective(axes_[k]);
  }
  const auto tgt = lateral_targets(sig);
  auto& m = s.metrics;
  const double q = sig[0] - sig[2];
  const double b_act = std::abs(q) > 0 ? (sig[1] - sig[2]) / q : 0.0;
  const double p_eff = (eff[0] + eff[1] + eff[2]) / 3;
  m["eps_1"] = m["axial_strain"] = ref_.strain(w, axes_[0]);
  m["eps_2"] = ref_.strain(w, axes_[1]);
  m["eps_3"] = ref_.strain(w, axes_[2]);
  m["volumetric_strain"] = ref_.volumetric(w);
  m["sigma_1"] = sig[0];
  m["sigma_2"] = sig[1];
  m["sigma_3"] = sig[2];
  m["u"] = stress.pore_pressure();
  m["p_total"] = (sig[0] + sig[1] + sig[2]) / 3;
  m["p_eff"] = p_eff;
  m["q"] = q;
  m["b_actual"] = b_act;
  m["sin_phi"] = eff[0] + eff[2] > 0 ? (eff[0] - eff[2]) / (eff[0] + eff[2]) : 0.0;
  m["void_ratio"] = void_ratio(w, v_solid_);
  m["strain_rate_1"] = rate_;
  m["inertial_number"] = inertial_number(rate_, d50_, rho_, p_eff);
  // b is undefined while q ~ 0 (the first steps of shear): its error counts once q exceeds
  // 5 % of the lateral target.
  m["servo_error_b"] = q > 0.05 * std::abs(tgt[1]) ? b_act - b_ : 0.0;
  m["servo_error_sigma3"] = tgt[1] != 0 ? (sig[2] - tgt[1]) / std::abs(tgt[1]) : 0.0;
  publish(s, sig);
}

json MixedShearServo::save() const {
  return {{"rate", rate_}, {"ref", ref_.save()}, {"active", active_}, {"stage", stage_}};
}

void MixedShearServo::load(const json& j) {
  if (j.empty()) return;
  rate_ = j.at("rate").get<double>();
  ref_.load(j.at("ref"));
  active_ = j.at("active").get<bool>();
  stage_ = j.at("stage").get<std::string>();
  resumed_ = true;
}

}  // namespace grainlab::servo
