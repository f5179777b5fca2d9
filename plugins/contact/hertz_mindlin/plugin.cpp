// Plugin entry of contact/hertz_mindlin: the parameter table and the factory.
#include "grainlab/plugin.hpp"
#include "hertz_mindlin.hpp"

using grainlab::P;
using grainlab::ParamType;

static grainlab::PluginInfo info() {
  return grainlab::make_plugin<grainlab::contact::HertzMindlin>(
      "contact/hertz_mindlin", "1.0",
      "Hertz normal and Mindlin tangential springs with restitution damping and a Coulomb "
      "cap (the paper's Eqs. 3-7), as LIGGGHTS `model hertz tangential history`. Reads "
      "materials E, nu (or rigid), restitution, mu_s (pair values: E*, G*, /material_pairs or "
      "geometric means). Writes "
      "fn, ft and the secant stiffness kn (for a rolling model after it).",
      {P("limit_force", ParamType::Bool, "",
         "clip the normal force at 0 (LIGGGHTS limitForce on); false = LIGGGHTS default, "
         "attraction allowed at the end of a damped contact, achieved e = input e")
           .def(false),
       P("tangential_damping", ParamType::Bool, "",
         "tangential dashpot gamma_t (LIGGGHTS tangential_damping, default on)")
           .def(true),
       P("history_rotation", ParamType::String, "",
         "how the tangential spring follows the contact plane: project (LIGGGHTS 3.8: add "
         "the increment, remove the normal component) or project_rescale (rotate keeping "
         "its length, as LAMMPS pair granular)")
           .def("project")
           .choices({"project", "project_rescale"}),
       P("coulomb_cap", ParamType::String, "",
         "what the Coulomb limit caps: elastic (LIGGGHTS: the spring force; while it sticks "
         "the dashpot is added unchecked, so |F_t| may exceed mu_s |F_n|) or total (spring + "
         "dashpot checked, spring truncated to carry the capped force: |F_t| <= mu_s |F_n| "
         "always)")
           .def("elastic")
           .choices({"elastic", "total"}),
       P("damping_calibration", ParamType::String, "",
         "how the damping follows from the restitution e: unclipped (LIGGGHTS: beta = ln e / "
         "sqrt(ln^2 e + pi^2), exact while the force may turn attractive; with limit_force "
         "the rebound is higher, 0.550 for e = 0.5) or clipped (beta solved so that an impact "
         "with the force clipped at 0 rebounds at exactly e; needs limit_force: true; with "
         "coulomb_cap: total both e and |F_t| <= mu_s F_n hold)")
           .def("unclipped")
           .choices({"unclipped", "clipped"}),
       P("impact_speed_floor", ParamType::Number, "m/s",
         "lowest impact speed assumed by the Hertz time-step estimate")
           .def(1.0)
           .min(0, true)});
}
GRAINLAB_PLUGIN(info)
