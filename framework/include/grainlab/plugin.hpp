#pragma once
// What a plugin library exports. Each plugin is one shared library with two symbols:
//   grainlab_abi     (int)                 read first: a mismatch is refused before any C++
//                                          type crosses the boundary
//   grainlab_plugin  (PluginInfo (*)())    the description and factory
// Write GRAINLAB_PLUGIN(function) once in the plugin's source.
#include <boost/dll/alias.hpp>
#include <memory>
#include <string>
#include <vector>

#include "grainlab/component.hpp"
#include "grainlab/params.hpp"
#include "grainlab/version.hpp"

namespace grainlab {

struct PluginInfo {
  std::string name;      // "contact/hertz_mindlin": category/name
  std::string category;  // contact, drag, fluid, servo, sink, generator
  std::string version;   // the plugin's own version
  std::string doc;       // one paragraph
  std::vector<ParamDecl> params;
  std::function<std::unique_ptr<Component>()> create;
};

using PluginInfoFn = PluginInfo (*)();

template <class T>
PluginInfo make_plugin(std::string name, std::string version, std::string doc,
                       std::vector<ParamDecl> params) {
  PluginInfo p;
  p.name = std::move(name);
  p.category = p.name.substr(0, p.name.find('/'));
  p.version = std::move(version);
  p.doc = std::move(doc);
  p.params = std::move(params);
  p.create = [] { return std::unique_ptr<Component>(new T()); };
  return p;
}

}  // namespace grainlab

#define GRAINLAB_PLUGIN(info_fn)                                                   \
  extern "C" BOOST_SYMBOL_EXPORT const int grainlab_abi = ::grainlab::kAbiVersion; \
  BOOST_DLL_ALIAS(info_fn, grainlab_plugin)
