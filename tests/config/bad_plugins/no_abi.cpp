// Exports the factory but not grainlab_abi (e.g. written without GRAINLAB_PLUGIN).
#include <grainlab/plugin.hpp>

namespace {
class S : public grainlab::Sink {
  void observe(const grainlab::SimState&, grainlab::Recorder&) override {}
};
grainlab::PluginInfo info() { return grainlab::make_plugin<S>("sink/no_abi", "1", "", {}); }
}  // namespace

BOOST_DLL_ALIAS(info, grainlab_plugin)
