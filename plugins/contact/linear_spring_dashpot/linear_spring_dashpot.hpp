#pragma once
// contact/linear_spring_dashpot: Cundall-Strack linear normal and tangential springs with
// restitution dashpots and a Coulomb cap (for comparison with Hertz-Mindlin).
#include <vector>

#include "grainlab/component.hpp"

namespace grainlab::contact {

struct LinearPair {
  double gn_coef = 0;  // 2 zeta sqrt(k_n): gamma_n = gn_coef sqrt(m*)
  double gt_coef = 0;  // 2 zeta sqrt(k_t): gamma_t = gt_coef sqrt(m*)
  double mu_s = 0;
};

class LinearSpringDashpot : public ContactModel {
 public:
  void setup(Setup& s) override;
  std::vector<HistoryDecl> history() const override;
  void materials_changed(const Materials& m, const Walls& w) override;
  void compute(ContactBatch& b, std::size_t history_base) override;
  std::vector<TimeStepEstimate> critical_time_steps(const SimState& s) const override;

  double kn = 0, kt = 0;  // N/m
  bool limit_force = false, tangential_damping = true;
  bool clipped_calibration = false;  // damping solved for the clipped force (needs limit_force)

 private:
  std::size_t n_mat_ = 0;
  std::vector<LinearPair> pairs_;
};

}  // namespace grainlab::contact
