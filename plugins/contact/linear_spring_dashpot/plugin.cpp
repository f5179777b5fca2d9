// Plugin entry of contact/linear_spring_dashpot: the parameter table and the factory.
#include "grainlab/plugin.hpp"
#include "linear_spring_dashpot.hpp"

using grainlab::P;
using grainlab::ParamType;

static grainlab::PluginInfo info() {
  return grainlab::make_plugin<grainlab::contact::LinearSpringDashpot>(
      "contact/linear_spring_dashpot", "1.0",
      "Cundall-Strack linear normal and tangential springs, dashpots from the restitution "
      "(exact for a linear oscillator), Coulomb cap with a truncated tangential spring. "
      "Reads materials restitution and mu_s (pair values: /material_pairs or geometric means). "
      "Writes fn, ft and kn.",
      {P("kn", ParamType::Number, "N/m", "normal spring stiffness").min(0, true),
       P("kt", ParamType::Number, "N/m",
         "tangential spring stiffness; 0 = kt_over_kn x kn")
           .def(0.0)
           .min(0),
       P("kt_over_kn", ParamType::Number, "1",
         "k_t / k_n when kt = 0 (2/7 gives equal normal and tangential periods for a "
         "sphere)")
           .def(2.0 / 7.0)
           .min(0, true),
       P("limit_force", ParamType::Bool, "", "clip the normal force at 0").def(false),
       P("damping_calibration", ParamType::String, "",
         "how the damping ratio follows from e: unclipped (zeta = -ln e / sqrt(ln^2 e + pi^2), "
         "exact while the force may turn attractive) or clipped (the closed form of the "
         "clipped impact inverted, so that it rebounds at exactly e; needs limit_force: true)")
           .def("unclipped")
           .choices({"unclipped", "clipped"}),
       P("tangential_damping", ParamType::Bool, "", "tangential dashpot on").def(true)});
}
GRAINLAB_PLUGIN(info)
