// sink/sff: the stress rebuilt from the anisotropy tensors by the stress-force-fabric
// relation (Eq. 40) beside the Love-Weber stress (Eq. 39), and sin(phi') from each (the
// paper's Fig. 18). Series /series/sff. Math: plugins/sink/_micromech.
#include <optional>

#include "grainlab/component.hpp"
#include "grainlab/micromech/columns.hpp"
#include "grainlab/micromech/gather.hpp"
#include "grainlab/micromech/love_weber.hpp"
#include "grainlab/micromech/sff.hpp"
#include "grainlab/plugin.hpp"

namespace {

using namespace grainlab;
using namespace grainlab::micromech;

class Sff : public Sink {
 public:
  void setup(Setup& s) override {
    params_ = s.params;
    bins_.emplace(axis_from_name(s.params, "polar_axis"));
    lw_walls_ = s.params.flag("lw_walls");
  }

  void observe(const SimState& s, Recorder& out) override {
    const double V = averaging_volume(s, params_);
    const ContactSet pairs = gather_pairs(s);
    const Anisotropy a = analyse(pairs, *bins_);

    ContactSet all = pairs;
    if (lw_walls_) all.append(gather_walls(s));
    const Mat3 lw = love_weber(all, V);
    const SffScale scale = sff_scale(pairs, V);
    const Mat3 sff = sff_stress(scale, a.binned.f0, a.ar, a.binned.an, a.binned.at);
    const Mat3 sffd = sff_stress(scale, a.direct.f0, a.ar, a.direct.an, a.direct.at);
    const StressInvariants il = invariants(lw), is = invariants(sff), id = invariants(sffd);

    Columns c = {
        {"axial_strain", s.metric("axial_strain")},
        {"time", s.time},
        {"sin_phi_lw", il.sin_phi},
        {"sin_phi_sff", is.sin_phi},
        {"p_lw", il.p},
        {"p_sff", is.p},
        {"q_lw", il.q},
        {"q_sff", is.q},
        {"b_lw", il.b},
        {"b_sff", is.b},
        {"sin_phi_sff_direct", id.sin_phi},
        {"p_sff_direct", id.p},
        {"q_sff_direct", id.q},
        {"m_v", scale.m_v},
        {"l0", scale.l0},
        {"f0", a.binned.f0},
        {"volume", V},
    };
    add_components(c, "sigma_lw", lw);
    add_components(c, "sigma_sff", sff);
    out.row("sff", c);
  }

 private:
  Params params_;
  std::optional<SphereBins> bins_;
  bool lw_walls_ = true;
};

PluginInfo info() {
  auto params = common_params();
  params.push_back(P("lw_walls", ParamType::Bool, "",
                     "include wall contacts in the Love-Weber stress (equals the wall stress in "
                     "equilibrium); SFF always uses particle pairs only")
                       .def(true));
  return make_plugin<Sff>(
      "sink/sff", "1.0",
      "Stress-force-fabric stress (Eq. 40, Chantawarangul) from a^r and the binned (and "
      "direct) a^n, a^t, beside the Love-Weber stress (Eq. 39, compression positive): "
      "p, q = sigma_1 - sigma_3, sin(phi') and b from each. m_v = 2 N_c / V, l0 = mean "
      "contact-vector length (half the branch), fixed by the isotropic check. Series 'sff'. "
      "See docs/micromechanics.md.",
      params);
}

}  // namespace

GRAINLAB_PLUGIN(info)
