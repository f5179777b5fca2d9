// Plugin entry of contact/epsd_rolling: the parameter table and the factory.
#include "epsd_rolling.hpp"
#include "grainlab/plugin.hpp"

using grainlab::P;
using grainlab::ParamType;

static grainlab::PluginInfo info() {
  return grainlab::make_plugin<grainlab::contact::EpsdRolling>(
      "contact/epsd_rolling", "1.0",
      "Elastic-plastic spring-dashpot rolling resistance (Ai et al. 2011 type C, f = 0; "
      "the paper's Eqs. 8-15), as LIGGGHTS `rolling_friction epsd` (stiffness \"epsd\") or "
      "`epsd3` (\"epsd3\"). Must come after a normal model (reads its kn and fn). Reads "
      "materials mu_r, eta_r (and beta_r for epsd3); pair values: /material_pairs or geometric means.",
      {P("stiffness", ParamType::String, "",
         "rolling stiffness k_r: epsd = 2.25 mu_r^2 k_n R*^2 (LIGGGHTS epsd, the bench), "
         "epsd3 = beta_r mu_r^2 k_n R*^2 (LIGGGHTS epsd3, beta_r from the materials), "
         "coefficient = c_r k_n R*^2 (e.g. c_r = 0.3, the paper's Eq. 10 read literally)")
           .def("epsd")
           .choices({"epsd", "epsd3", "coefficient"}),
       P("c_r", ParamType::Number, "1", "k_r / (k_n R*^2) when stiffness = coefficient")
           .def(0.0)
           .min(0)});
}
GRAINLAB_PLUGIN(info)
