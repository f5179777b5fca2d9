#include "grainlab/servo/mixed_shear.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "grainlab/cell_test/loading.hpp"
#include "grainlab/cell_test/quasi_static.hpp"
#include "grainlab/errors.hpp"

namespace grainlab::servo {

using namespace grainlab::cell_test;  // the cell's axes, strains and measures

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
      P("integral_steps", ParamType::Number, "steps",
        "integral time of the stress servo: the summed error over this many steps is "
        "corrected like the present error, which removes the steady lag of a wall that must "
        "keep moving (docs/servos.md); 0 = proportional only")
          .def(400.0).min(0),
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
  integral_steps_ = su.params.num("integral_steps");
}

void MixedShearServo::stage_begin(SimState& s) {
  require_cell(s, name());
  std::array<double, 3> sig{};
  const StressReader rd(s);
  for (int k = 0; k < 3; ++k) sig[k] = rd.total(axes_[k]);
  const bool keep = resumed_ && active_ && stage_ == s.stage;  // mid-stage checkpoint
  // The grain scale of the stage's start, kept on a resume inside it (summed again in the
  // checkpoint's particle order it differs in the last bits).
  if (!keep || !(d50_ > 0)) {
    d50_ = mass_median_diameter(s.particles);
    rho_ = grain_density(s.particles);
  }
  resumed_ = false;
  if (!keep) {
    ref_.capture(s.walls);
    integral_ = {0, 0};
    if (rate_param_ > 0) {
      rate_ = rate_param_;
    } else {
      double p_eff = 0;
      for (int a = 0; a < 3; ++a) p_eff += rd.effective(a) / 3;
      if (!(p_eff > 0)) {
        std::ostringstream o;
        o << pointer_ << "/params/strain_rate: 0 asks for a rate from the inertial number, "
          << "but the sample carries no stress at the start of stage '" << s.stage
          << "' (p' = " << p_eff << " Pa); consolidate first or give strain_rate > 0";
        throw RunError(o.str());
      }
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
  // The walls move from the first step on (control() runs after each step; a fluid that
  // keeps the volume needs the lateral walls to answer direction 1 from the start), and the
  // metrics are this stage's before its end condition is first checked. A stage resumed
  // inside keeps the checkpoint's wall speeds.
  if (keep) {
    publish_metrics(s, rd);
    return;
  }
  control(s, rd);
}

void MixedShearServo::stage_end(SimState& s) {
  for (int a = 0; a < 3; ++a) set_axis_speed(s.walls, a, 0.0);
  active_ = false;
}

void MixedShearServo::control(SimState& s, const StressReader& stress) {
  Walls& w = s.walls;
  const double S = stress.volumetric_stiffness();
  if (std::isinf(S)) s.fluid->set_reaction(reaction_pore_pressure(stress));
  std::array<double, 3> sig{};
  for (int k = 0; k < 3; ++k) sig[k] = stress.total(axes_[k]);
  // Direction 1: constant engineering rate (wall speed from the reference length).
  const double v1 = 0.5 * rate_ * ref_.L0[axes_[0]];
  set_axis_speed(w, axes_[0], v1);
  // Directions 2, 3: stress-controlled towards the subclass' total-stress targets, solved
  // together because a pore fluid couples them (and direction 1) through u.
  const auto tgt = lateral_targets(sig);
  k_.measure(s);
  const double v_max = speed_factor_ * v1;
  CoupledStep st;
  std::array<double, 2> err{};
  for (int k = 0; k < 2; ++k) {
    const int ax = axes_[k + 1];
    err[k] = tgt[k] - sig[k + 1];
    const double integral = integral_steps_ > 0 ? (integral_[k] + err[k]) / integral_steps_ : 0.0;
    st.demand[k] = law_.alpha * (err[k] + integral);
    st.contact[k] = k_.axis(w, ax) / face_area(w, ax);
    st.g[k] = 2 / w.length(ax);
  }
  st.g_driven = 2 / w.length(axes_[0]);
  st.d_driven = v1 * s.dt;
  st.S = S;
  const bool rigid = std::isinf(S);
  if (rigid) st.volume_excess = (w.volume() - ref_.V0) / w.volume();
  CoupledMotion m = solve_coupled(st);
  std::array<double, 2> v{};
  std::array<bool, 2> capped{};
  if (rigid && m.solved) {
    // Constant volume first: past the speed cap only the deviatoric part of the motion
    // (the part that keeps V) is scaled down, so the volume holds while b catches up.
    CoupledStep vol = st;
    vol.demand = {0, 0};
    const CoupledMotion base = solve_coupled(vol);
    double scale = 1;
    for (int k = 0; k < 2; ++k) {
      const double dev = m.d[k] - base.d[k], cap = v_max * s.dt;
      if (std::abs(m.d[k]) > cap && dev != 0)
        scale = std::min(scale, std::max(0.0, ((dev > 0 ? cap : -cap) - base.d[k]) / dev));
    }
    for (int k = 0; k < 2; ++k) {
      m.d[k] = base.d[k] + scale * (m.d[k] - base.d[k]);
      capped[k] = scale < 1;
    }
  }
  for (int k = 0; k < 2; ++k) {
    // Without any stiffness to scale by (a loose sample), the wall closes in at v_max.
    const bool scaled = m.solved || st.contact[k] > 0;
    const double raw = scaled ? m.d[k] / s.dt : (err[k] > 0 ? v_max : (err[k] < 0 ? -v_max : 0.0));
    v[k] = std::clamp(raw, -v_max, v_max);
    capped[k] = capped[k] || v[k] != raw;
  }
  for (int k = 0; k < 2; ++k) {
    set_axis_speed(w, axes_[k + 1], v[k]);
    if (!capped[k]) integral_[k] += err[k];  // conditional integration: no wind-up at the cap
  }
  publish_metrics(s, stress);
}

double MixedShearServo::reaction_pore_pressure(const StressReader& stress) const {
  // The u that makes the total sigma_3 equal its target: f(u) = target_3(sig' + u) -
  // (sig'_3 + u) = 0. Both subclasses' targets are linear in u, so two evaluations solve it.
  std::array<double, 3> eff{};
  for (int k = 0; k < 3; ++k) eff[k] = stress.effective(axes_[k]);
  auto f = [&](double u) {
    const std::array<double, 3> sig{eff[0] + u, eff[1] + u, eff[2] + u};
    return lateral_targets(sig)[1] - sig[2];
  };
  const double h = std::max(std::abs(eff[2]), 1.0);
  const double f0 = f(0), f1 = f(h);
  return f1 != f0 ? -f0 * h / (f1 - f0) : 0.0;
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
  m["p_total"] = (sig[0] + sig[1] + sig[2]) / 3;
  m["p_eff"] = p_eff;
  m["q"] = q;
  m["b_actual"] = b_act;
  m["sin_phi"] = eff[0] + eff[2] > 0 ? (eff[0] - eff[2]) / (eff[0] + eff[2]) : 0.0;
  m["strain_rate_1"] = rate_;
  m["inertial_number"] = inertial_number(rate_, d50_, rho_, p_eff);
  // b is undefined while q ~ 0 (the first steps of shear): its error counts once q exceeds
  // 5 % of the lateral target.
  m["servo_error_b"] = q > 0.05 * std::abs(tgt[1]) ? b_act - b_ : 0.0;
  m["servo_error_sigma3"] = tgt[1] != 0 ? (sig[2] - tgt[1]) / std::abs(tgt[1]) : 0.0;
  publish(s, sig);
}

std::vector<TimeScale> MixedShearServo::time_scales(const SimState& s) const {
  auto out = loading_time_scale(rate_, "the shear's strain rate of direction 1");
  // Each step removes the fraction alpha of the lateral stress error, a pore pressure's
  // share included (S in the 2 x 2 system): the loop's correction time is dt / alpha. A
  // fluid that updates u only every T holds that share fixed for T; the stability map
  // (docs/speed-accuracy.md) saw the loop fail at T of about 4 of these.
  if (s.dt > 0 && law_.alpha > 0) {
    std::ostringstream o;
    o << "the lateral walls' correction time dt / alpha, alpha = " << law_.alpha;
    out.push_back({"servo.correction_time", s.dt / law_.alpha, o.str()});
  }
  return out;
}

json MixedShearServo::save() const {
  return {{"rate", rate_}, {"ref", ref_.save()}, {"active", active_}, {"stage", stage_},
          {"integral", integral_}, {"d50", d50_}, {"rho", rho_}};
}

void MixedShearServo::load(const json& j) {
  if (j.empty()) return;
  rate_ = j.at("rate").get<double>();
  ref_.load(j.at("ref"));
  active_ = j.at("active").get<bool>();
  stage_ = j.at("stage").get<std::string>();
  integral_ = j.value("integral", std::array<double, 2>{0, 0});
  d50_ = j.value("d50", 0.0);
  rho_ = j.value("rho", 0.0);
  resumed_ = true;
}

}  // namespace grainlab::servo
