// Claims a future ABI: the registry must refuse it before calling anything in it.
#include <grainlab/plugin.hpp>

namespace {
class S : public grainlab::Sink {
  void observe(const grainlab::SimState&, grainlab::Recorder&) override {}
};
grainlab::PluginInfo info() { return grainlab::make_plugin<S>("sink/future", "1", "", {}); }
}  // namespace

extern "C" BOOST_SYMBOL_EXPORT const int grainlab_abi = ::grainlab::kAbiVersion + 41;
BOOST_DLL_ALIAS(info, grainlab_plugin)
