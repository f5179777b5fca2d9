// Plugin entry of drag/gidaspow: the parameter table and the factory.
#include "gidaspow.hpp"
#include "grainlab/plugin.hpp"

using grainlab::P;
using grainlab::ParamType;

static grainlab::PluginInfo info() {
  return grainlab::make_plugin<grainlab::drag::Gidaspow>(
      "drag/gidaspow", "1.0",
      "Gidaspow (1994) interphase momentum exchange coefficient beta (kg/m^3/s): Ergun for "
      "a_f <= switch_fraction, Wen-Yu above (C_d = 24/Re (1 + 0.15 Re^0.687), 0.44 for "
      "Re >= 1000, Re = a_f rho_f |slip| d_p / mu_f); blend step (Gidaspow) or smooth "
      "(Huilin-Gidaspow arctan weight). Force per unit volume = beta (u_f - v_p).",
      {P("switch_fraction", ParamType::Number, "1",
         "fluid fraction where Ergun hands over to Wen-Yu, in (0, 1)")
           .def(0.8)
           .min(0, true)
           .max(1),
       P("blend", ParamType::String, "",
         "step: Gidaspow's switch; smooth: Huilin-Gidaspow arctan blend centred on the switch")
           .def("step")
           .choices({"step", "smooth"})});
}
GRAINLAB_PLUGIN(info)
