// sink/fabric_anisotropy: the fabric tensor and the contact-force anisotropy tensors
// (paper section 4.2, Eqs. 25-38), binned on the 36 x 18 sphere and estimated directly,
// recorded as the time series /series/fabric. Math: plugins/sink/_micromech.
#include <optional>

#include "grainlab/component.hpp"
#include "grainlab/micromech/columns.hpp"
#include "grainlab/micromech/gather.hpp"
#include "grainlab/plugin.hpp"

namespace {

using namespace grainlab;
using namespace grainlab::micromech;

class FabricAnisotropy : public Sink {
 public:
  void setup(Setup& s) override {
    bins_.emplace(axis_from_name(s.params, "polar_axis"));
  }

  void observe(const SimState& s, Recorder& out) override {
    const ContactSet pairs = gather_pairs(s);
    const Anisotropy a = analyse(pairs, *bins_);
    const Principal pR = principal(a.R);
    const Principal pn = principal(a.binned.an), pt = principal(a.binned.at);
    const Principal pnd = principal(a.direct.an), ptd = principal(a.direct.at);
    const double np = double(s.particles.size());

    Columns c = {
        {"axial_strain", s.metric("axial_strain")},
        {"time", s.time},
        {"contacts", double(a.contacts)},
        {"coordination", np > 0 ? 2.0 * double(a.contacts) / np : 0.0},
        {"a_r_d", deviatoric_coefficient(a.ar)},
        {"a_n_d", deviatoric_coefficient(a.binned.an)},
        {"a_t_d", deviatoric_coefficient(a.binned.at)},
        {"a_n_d_direct", deviatoric_coefficient(a.direct.an)},
        {"a_t_d_direct", deviatoric_coefficient(a.direct.at)},
        {"f0", a.binned.f0},
        {"f0_direct", a.direct.f0},
        {"empty_bins", double(a.binned.empty_bins)},
        {"floored_weights", double(a.direct.floored)},
    };
    add_principal_values(c, "R", pR);
    add_principal_values(c, "a_n", pn);
    add_principal_values(c, "a_t", pt);
    add_principal_values(c, "a_n_direct", pnd);
    add_principal_values(c, "a_t_direct", ptd);
    add_principal_directions(c, "R", pR);
    add_principal_directions(c, "a_n", pn);
    add_principal_directions(c, "a_t", pt);
    add_principal_directions(c, "a_n_direct", pnd);
    add_principal_directions(c, "a_t_direct", ptd);
    add_components(c, "a_r", a.ar);
    add_components(c, "a_n", a.binned.an);
    add_components(c, "a_t", a.binned.at);
    add_components(c, "a_n_direct", a.direct.an);
    add_components(c, "a_t_direct", a.direct.at);
    out.row("fabric", c);
  }

 private:
  std::optional<SphereBins> bins_;
};

PluginInfo info() {
  return make_plugin<FabricAnisotropy>(
      "sink/fabric_anisotropy", "1.0",
      "Fabric tensor R and anisotropy a^r (Eq. 28), normal and tangential contact-force "
      "anisotropies a^n, a^t binned on the 36 x 18 sphere (Eqs. 29-35) and estimated "
      "directly (bin-free, density-weighted), deviatoric coefficients a_d (Eqs. 36-38), "
      "principal values and directions; particle-particle contacts only. Series 'fabric'. "
      "See docs/micromechanics.md.",
      {common_params()[1]});
}

}  // namespace

GRAINLAB_PLUGIN(info)
