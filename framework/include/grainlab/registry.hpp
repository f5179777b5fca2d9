#pragma once
// Finds plugin libraries (libgrainlab_*.so) and loads them with Boost.DLL.
// Search order: GRAINLAB_PLUGIN_PATH (colon-separated), the build tree, the install prefix,
// <executable>/../lib/grainlab/plugins.
#include <memory>
#include <string>
#include <vector>

#include "grainlab/plugin.hpp"

namespace boost::dll { class shared_library; }

namespace grainlab {

struct LoadedPlugin {
  // Declared first so it is destroyed last: `info` holds code (the factory) from the library.
  std::shared_ptr<boost::dll::shared_library> lib;
  PluginInfo info;
  std::string library;  // absolute path of the .so
};

class Registry {
 public:
  static std::vector<std::string> default_search_paths();
  // Loads every libgrainlab_*.so in the directories (non-existent ones are skipped).
  // Throws PluginError on an ABI mismatch, a missing symbol or two plugins with one name.
  void scan(const std::vector<std::string>& dirs);
  void load_library(const std::string& path);
  // Throws PluginError for an unknown name, listing the known ones of that category.
  const LoadedPlugin& get(const std::string& name) const;
  bool has(const std::string& name) const;
  std::vector<const LoadedPlugin*> all() const;               // sorted by name
  std::vector<const LoadedPlugin*> category(const std::string& c) const;
  std::unique_ptr<Component> create(const std::string& name) const;
  static const std::vector<std::string>& categories();        // the known categories
 private:
  std::vector<LoadedPlugin> plugins_;
};

// The registry with the default search paths, loaded once per process.
Registry& default_registry();

}  // namespace grainlab
