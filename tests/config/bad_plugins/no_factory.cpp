// Exports grainlab_abi but no grainlab_plugin factory.
#include <grainlab/version.hpp>
#include <boost/config.hpp>

extern "C" BOOST_SYMBOL_EXPORT const int grainlab_abi = ::grainlab::kAbiVersion;
