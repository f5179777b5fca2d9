#pragma once
// contact/epsd_rolling: elastic-plastic spring-dashpot rolling resistance (Ai et al. 2011
// type C, f = 0), the paper's Eqs. 8-15, as LIGGGHTS `rolling_friction epsd` / `epsd3`.
// Composes after a normal model: reads the kn and fn it wrote; adds a couple to batch m.
#include <vector>

#include "grainlab/component.hpp"
#include "grainlab/simd.hpp"

namespace grainlab::contact {

enum class RollingStiffness { Epsd, Epsd3, Coefficient };

struct EpsdPair {
  double cr = 0;    // k_r = cr k_n R*^2  (2.25 mu_r^2 | beta_r mu_r^2 | c_r)
  double mu_r = 0;
  double eta_r = 0;
};

class EpsdRolling : public ContactModel {
 public:
  void setup(Setup& s) override;
  std::vector<HistoryDecl> history() const override;
  void materials_changed(const Materials& m, const Walls& w) override;
  void compute(ContactBatch& b, std::size_t history_base) override;

  RollingStiffness stiffness = RollingStiffness::Epsd;
  double c_r = 0;  // used with RollingStiffness::Coefficient
  SimdLevel simd = simd_level();  // the kernel's vector width (same bits at every level)

  const std::vector<EpsdPair>& table() const { return pairs_; }

 private:
  std::size_t n_mat_ = 0;
  std::vector<EpsdPair> pairs_;
};

}  // namespace grainlab::contact
