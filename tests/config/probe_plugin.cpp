// Test-only plugin "sink/config_probe": one parameter of every type, so the validation
// tests do not depend on the declarations of the real plugins. Its sink records the
// particle count and the `scale` parameter times the time, enough for a load-and-run check.
#include <grainlab/plugin.hpp>

#ifndef PROBE_NAME
#define PROBE_NAME "sink/config_probe"
#endif

#include <stdexcept>

namespace {
class Probe : public grainlab::Sink {
 public:
#ifdef PROBE_THROW_IN_CONSTRUCTOR  // the registry must name the plugin whose factory threw
  Probe() { throw std::runtime_error("the probe's constructor failed"); }
#endif
  void setup(grainlab::Setup& s) override {
#ifdef PROBE_THROW_IN_SETUP  // the scheduler must name the plugin whose setup threw
    throw std::out_of_range("the probe's setup failed");
#endif
    scale_ = s.params.num("scale");
  }
  void observe(const grainlab::SimState& s, grainlab::Recorder& out) override {
    out.row("probe", {{"n", double(s.particles.size())}, {"scaled_time", scale_ * s.time}});
  }
 private:
  double scale_ = 1;
};

grainlab::PluginInfo info() {
  using grainlab::P;
  using grainlab::ParamType;
  return grainlab::make_plugin<Probe>(
      PROBE_NAME, "0.3", "Test probe: records the particle count.",
      {P("mu_s", ParamType::Number, "1", "a friction-like bounded number").def(0.5).min(0).max(2),
       P("scale", ParamType::Number, "s", "strictly positive").def(1.0).min(0, true),
       P("count", ParamType::Integer, "1", "an integer").def(10).min(1),
       P("flag", ParamType::Bool, "", "a switch").def(false),
       P("mode", ParamType::String, "", "a choice").def("fast").choices({"fast", "exact"}),
       P("lo", ParamType::NumberArray, "m", "a 3-vector").def(grainlab::json::array({0, 0, 0})).size(3),
       P("cells", ParamType::IntegerArray, "1", "positive integers").def(grainlab::json::array({2, 2})).min(1),
       P("material", ParamType::String, "", "a material name").def("sand"),
       P("extra", ParamType::Object, "", "free-form").def(grainlab::json::object()),
       P("E", ParamType::Number, "Pa", "required stiffness").min(0, true)});
}
}  // namespace

GRAINLAB_PLUGIN(info)
