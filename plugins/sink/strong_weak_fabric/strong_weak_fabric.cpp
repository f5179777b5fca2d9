// sink/strong_weak_fabric: fabric tensors of the strong (fn >= mean fn) and weak
// particle-pair networks (Thornton & Antony 1998; the paper's Fig. 20). Series
// /series/strong_weak. Math: plugins/sink/_micromech.
#include "grainlab/component.hpp"
#include "grainlab/micromech/columns.hpp"
#include "grainlab/micromech/gather.hpp"
#include "grainlab/micromech/strong_weak.hpp"
#include "grainlab/plugin.hpp"

namespace {

using namespace grainlab;
using namespace grainlab::micromech;

class StrongWeakFabric : public Sink {
 public:
  void setup(Setup& s) override { threshold_ = s.params.num("threshold"); }

  void observe(const SimState& s, Recorder& out) override {
    const StrongWeak sw = strong_weak(gather_pairs(s), threshold_);
    const Principal ps = principal(sw.strong.R), pw = principal(sw.weak.R);
    Columns c = {
        {"axial_strain", s.metric("axial_strain")},
        {"time", s.time},
        {"mean_fn", sw.mean_fn},
        {"n_strong", double(sw.strong.contacts)},
        {"n_weak", double(sw.weak.contacts)},
        {"strong_force_share", sw.strong_force_share},
        {"a_r_d_strong", deviatoric_coefficient(sw.strong.ar)},
        {"a_r_d_weak", deviatoric_coefficient(sw.weak.ar)},
    };
    add_principal_values(c, "R_s", ps);
    add_principal_values(c, "R_w", pw);
    add_principal_directions(c, "R_s", ps);
    add_principal_directions(c, "R_w", pw);
    add_components(c, "R_s", sw.strong.R);
    add_components(c, "R_w", sw.weak.R);
    out.row("strong_weak", c);
  }

 private:
  double threshold_ = 1.0;
};

PluginInfo info() {
  return make_plugin<StrongWeakFabric>(
      "sink/strong_weak_fabric", "1.0",
      "Fabric tensors (Eq. 28) of the strong network (particle-pair contacts with fn >= "
      "threshold x mean fn) and of the weak network (the rest), their principal values and "
      "directions. Series 'strong_weak'. See docs/micromechanics.md.",
      {P("threshold", ParamType::Number, "1",
         "strong if fn >= threshold x mean fn (1: Thornton & Antony, as in the paper)")
           .def(1.0).min(0, true)});
}

}  // namespace

GRAINLAB_PLUGIN(info)
