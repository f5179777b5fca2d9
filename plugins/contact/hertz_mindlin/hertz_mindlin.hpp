#pragma once
// contact/hertz_mindlin: Hertz normal spring, Mindlin tangential spring (total form, history
// = tangential displacement), restitution damping, Coulomb cap -- the paper's Eqs. 3-7, as
// LIGGGHTS `model hertz tangential history` (3.8: normal_model_hertz.h,
// tangential_model_history.h).
#include <map>
#include <string>
#include <vector>

#include "grainlab/component.hpp"
#include "grainlab/simd.hpp"

namespace grainlab::contact {

// Everything of a pair type that does not depend on the overlap, so the kernel does two
// square roots per contact and no log.
struct HertzPair {
  double kn_coef = 0;  // (4/3) E*           : k_n = kn_coef sqrt(R* d_n)
  double kt_coef = 0;  // 8 G*               : k_t = kt_coef sqrt(R* d_n)
  double gn_coef = 0;  // -2 sqrt(5/6) beta sqrt(2 E*) : gamma_n = gn_coef sqrt(sqrt(R* d_n) m*)
  double gt_coef = 0;  // -2 sqrt(5/6) beta sqrt(8 G*) : gamma_t = gt_coef sqrt(sqrt(R* d_n) m*)
  double mu_s = 0;
};

class HertzMindlin : public ContactModel {
 public:
  void setup(Setup& s) override;
  std::vector<HistoryDecl> history() const override;
  void materials_changed(const Materials& m, const Walls& w) override;
  void compute(ContactBatch& b, std::size_t history_base) override;
  std::vector<TimeStepEstimate> critical_time_steps(const SimState& s) const override;
  std::vector<std::string> assess(const std::vector<TimeScale>& all) const override;

  // Options, also settable directly (tests).
  bool limit_force = false;        // clip F_n at 0 (LIGGGHTS limitForce on)
  bool tangential_damping = true;  // LIGGGHTS tangential_damping (default on)
  bool rescale_history = false;    // keep |d_t| when rotating it (LIGGGHTS 3.8 does not)
  bool coulomb_on_total = false;   // cap elastic + damping (LIGGGHTS caps the elastic part)
  double impact_speed_floor = 1.0; // m/s, lowest impact speed the Hertz estimate assumes
  bool clipped_calibration = false;  // damping solved for the clipped force (needs limit_force)
  SimdLevel simd = simd_level();     // the kernel's vector width (same bits at every level)

  const std::vector<HertzPair>& table() const { return pairs_; }

 private:
  std::size_t n_mat_ = 0;
  std::vector<HertzPair> pairs_;   // [mat_i * n_mat + mat_j]
  std::vector<double> E_, nu_;     // per material, for the time-step estimates
  std::vector<double> estar_;      // per pair
  std::map<double, double> clipped_beta_;  // e -> beta of the clipped calibration, solved once

  double damping_beta(double e, const std::string& where);
};

}  // namespace grainlab::contact
