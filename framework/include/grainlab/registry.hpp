#pragma once
// Finds plugin libraries (libgrainlab_*.so) and loads them with Boost.DLL.
// Search order: GRAINLAB_PLUGIN_PATH (colon-separated), the build tree's plugin folder (only
// for a core library inside that build tree), <core library's folder>/grainlab/plugins,
// <executable>/../lib/grainlab/plugins. A file that is no loadable plugin is skipped with a
// warning on stderr; it is an error only for an experiment that asks for its plugin.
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

// A libgrainlab_*.so in the search path that could not be loaded, and why.
struct SkippedLibrary {
  std::string file;    // absolute path
  std::string reason;  // "is truncated (...); rebuild or remove it"
};

class Registry {
 public:
  static std::vector<std::string> default_search_paths();
  // The search path for a given GRAINLAB_PLUGIN_PATH (may be null), core library and
  // executable location (search_paths.cpp); default_search_paths() passes the running ones.
  static std::vector<std::string> search_paths(const char* env, const std::string& core_library,
                                               const std::string& executable);
  // Loads every libgrainlab_*.so in the directories (non-existent ones are skipped). A file
  // that is not a loadable plugin (not ELF, truncated, dlopen fails, a missing symbol, an
  // ABI mismatch, a bad name) is recorded in skipped() with a warning on stderr. Throws
  // PluginError only for two plugins with one name.
  void scan(const std::vector<std::string>& dirs);
  // One library, asked for by path: any problem is a PluginError.
  void load_library(const std::string& path);
  const std::vector<SkippedLibrary>& skipped() const { return skipped_; }
  // Throws PluginError for an unknown name, listing the known ones of that category, or
  // naming the skipped library that would have held it and why it was skipped.
  const LoadedPlugin& get(const std::string& name) const;
  bool has(const std::string& name) const;
  std::vector<const LoadedPlugin*> all() const;               // sorted by name
  std::vector<const LoadedPlugin*> category(const std::string& c) const;
  std::unique_ptr<Component> create(const std::string& name) const;
  static const std::vector<std::string>& categories();        // the known categories
 private:
  std::vector<LoadedPlugin> plugins_;
  std::vector<SkippedLibrary> skipped_;
};

// The registry with the default search paths, loaded once per process.
Registry& default_registry();

}  // namespace grainlab
