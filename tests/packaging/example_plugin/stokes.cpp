// drag/stokes: Stokes drag on spheres at low particle Reynolds number, as an interphase
// momentum exchange coefficient. A sphere of diameter d in creeping flow feels
// F = 3 pi mu_f d (u_f - v_p); with (1 - a_f) / (pi d^3 / 6) spheres per unit volume the
// force per unit volume is beta (u_f - v_p) with
//     beta = 18 mu_f (1 - a_f) / d^2 * a_f^(-n)
// where a_f^(-n) is an optional crowding correction (n = 0: isolated spheres).
#include <cmath>
#include <grainlab/plugin.hpp>

namespace {

class Stokes : public grainlab::DragLaw {
 public:
  void setup(grainlab::Setup& s) override { n_ = s.params.num("exponent"); }

  // One call for all items: plain loops over the spans, no per-item virtual call.
  void beta(const grainlab::DragInput& in, std::span<double> out) const override {
    for (std::size_t i = 0; i < out.size(); ++i) {
      const double af = in.a_f[i], d = in.d_p[i];
      out[i] = 18.0 * in.mu_f * (1.0 - af) / (d * d) * std::pow(af, -n_);
    }
  }

 private:
  double n_ = 0;
};

grainlab::PluginInfo info() {
  using grainlab::P;
  using grainlab::ParamType;
  return grainlab::make_plugin<Stokes>(
      "drag/stokes", "1.0",
      "Stokes drag, beta = 18 mu_f (1 - a_f) / d_p^2 * a_f^-n; valid for particle Reynolds "
      "numbers below about 1.",
      {P("exponent", ParamType::Number, "1", "crowding correction a_f^-n (0: isolated spheres)")
           .def(0.0).min(0).max(10)});
}

}  // namespace

GRAINLAB_PLUGIN(info)
