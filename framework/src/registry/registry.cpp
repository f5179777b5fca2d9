// The plugin registry: finds libgrainlab_*.so files, checks the ABI version before any C++
// type crosses the boundary, then reads each library's PluginInfo.
#include "grainlab/registry.hpp"

#include <dlfcn.h>

#include <algorithm>

#include <boost/dll/shared_library.hpp>
#include <boost/filesystem.hpp>
#include <iostream>
#include <mutex>

#include "elf_check.hpp"
#include "grainlab/errors.hpp"

namespace fs = boost::filesystem;

namespace grainlab {
namespace {

std::string list_or_none(const std::vector<std::string>& v) {
  std::string s;
  for (auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s.empty() ? "(none)" : s;
}

std::string categories_text() { return list_or_none(Registry::categories()); }

bool known_category(const std::string& c) {
  auto& cs = Registry::categories();
  return std::find(cs.begin(), cs.end(), c) != cs.end();
}

// "category/name" with a known category; returns "" when fine, else the problem.
std::string name_problem(const std::string& name) {
  auto slash = name.find('/');
  if (slash == std::string::npos || slash == 0 || slash + 1 == name.size() ||
      name.find('/', slash + 1) != std::string::npos)
    return "plugin name '" + name + "' is not of the form 'category/name' (categories: " +
           categories_text() + ")";
  std::string cat = name.substr(0, slash);
  if (!known_category(cat))
    return "plugin name '" + name + "' has an unknown category '" + cat + "' (categories: " +
           categories_text() + ")";
  return "";
}

bool is_plugin_file(const fs::path& p) {
  std::string f = p.filename().string();
  return f.size() > 13 && f.rfind("libgrainlab_", 0) == 0 && p.extension() == ".so";
}

// Why a file is no usable plugin library: the sentence after its path.
struct Unloadable {
  std::string reason;
};

LoadedPlugin open_plugin(const fs::path& abs) {
  if (auto problem = detail::elf_problem(abs); !problem.empty()) throw Unloadable{problem + "; rebuild or remove it"};
  auto lib = std::make_shared<boost::dll::shared_library>();
  try {
    lib->load(abs, boost::dll::load_mode::rtld_lazy | boost::dll::load_mode::rtld_local);
  } catch (const std::exception& e) {
    throw Unloadable{std::string("cannot be loaded (") + e.what() + "); rebuild or remove it"};
  }
  // Plugins stay mapped until the process exits: a copy of a PluginInfo (its std::function
  // factory) or a component may outlive the registry that loaded it, and unloading code
  // still referenced crashes far from the cause. RTLD_NODELETE keeps the library mapped
  // when the handle is closed (a handle object never freed was a leak LeakSanitizer found).
  ::dlopen(abs.c_str(), RTLD_LAZY | RTLD_NOLOAD | RTLD_NODELETE);
  // The ABI number first: it is a plain int, safe to read whatever the library was built with.
  if (!lib->has("grainlab_abi"))
    throw Unloadable{"lacks the symbol 'grainlab_abi' (is GRAINLAB_PLUGIN(...) in its source?)"};
  int abi = lib->get<const int>("grainlab_abi");
  if (abi != kAbiVersion)
    throw Unloadable{"was built for grainlab ABI " + std::to_string(abi) + " but this grainlab has ABI " +
                     std::to_string(kAbiVersion) + "; rebuild the plugin against this grainlab"};
  if (!lib->has("grainlab_plugin"))
    throw Unloadable{"lacks the symbol 'grainlab_plugin' (is GRAINLAB_PLUGIN(...) in its source?)"};
  LoadedPlugin lp;
  try {
    lp.info = lib->get_alias<PluginInfo()>("grainlab_plugin")();
  } catch (const std::exception& e) {
    throw Unloadable{std::string("failed to describe itself: ") + e.what()};
  }
  if (auto problem = name_problem(lp.info.name); !problem.empty()) throw Unloadable{"declares a bad name: " + problem};
  lp.info.category = lp.info.name.substr(0, lp.info.name.find('/'));
  if (!lp.info.create) throw Unloadable{"(" + lp.info.name + ") has no factory"};
  lp.library = abs.string();
  lp.lib = std::move(lib);
  return lp;
}

void add_unique(std::vector<LoadedPlugin>& plugins, LoadedPlugin lp) {
  for (auto& p : plugins)
    if (p.info.name == lp.info.name)
      throw PluginError("two plugins are named '" + lp.info.name + "': " + p.library + " and " + lp.library +
                        "; remove one of them");
  plugins.push_back(std::move(lp));
}

// Could the skipped file have held `name`? Its file name libgrainlab_<category>_<name>.so
// (grainlab_add_plugin's) or libgrainlab_<name>.so.
bool may_hold(const SkippedLibrary& s, const std::string& name) {
  const std::string stem = fs::path(s.file).stem().string().substr(std::string("libgrainlab_").size());
  std::string flat = name;
  std::replace(flat.begin(), flat.end(), '/', '_');
  return stem == flat || stem == name.substr(name.find('/') + 1);
}

}  // namespace

const std::vector<std::string>& Registry::categories() {
  static const std::vector<std::string> c = {"contact", "drag", "fluid", "servo", "sink", "generator"};
  return c;
}

void Registry::scan(const std::vector<std::string>& dirs) {
  // The same directory reached twice (env and build tree) is read once. A name found in an
  // earlier directory shadows the same name in a later one, like PATH: an installed copy
  // of the build tree's plugins is not a conflict. Two files with one name in the same
  // directory are.
  std::vector<fs::path> seen;
  for (auto& d : dirs) {
    boost::system::error_code ec;
    fs::path dir = fs::canonical(d, ec);
    if (ec || !fs::is_directory(dir)) continue;
    if (std::find(seen.begin(), seen.end(), dir) != seen.end()) continue;
    seen.push_back(dir);
    std::vector<fs::path> files;
    for (auto& e : fs::directory_iterator(dir))
      if (is_plugin_file(e.path()) && fs::is_regular_file(e.path())) files.push_back(e.path());
    std::sort(files.begin(), files.end());
    std::vector<std::string> from_earlier_dirs;
    for (auto& p : plugins_) from_earlier_dirs.push_back(p.info.name);
    for (auto& f : files) {
      LoadedPlugin lp;
      try {
        lp = open_plugin(f);
      } catch (const Unloadable& u) {  // skipped: an error only for an experiment that needs it
        skipped_.push_back({f.string(), u.reason});
        std::cerr << "warning: skipping plugin library " << f.string() << ": it " << u.reason << "\n";
        continue;
      }
      if (std::find(from_earlier_dirs.begin(), from_earlier_dirs.end(), lp.info.name) !=
          from_earlier_dirs.end())
        continue;  // shadowed
      add_unique(plugins_, std::move(lp));
    }
  }
}

void Registry::load_library(const std::string& path) {
  const fs::path abs = fs::absolute(path);
  try {
    add_unique(plugins_, open_plugin(abs));
  } catch (const Unloadable& u) {  // asked for by name: an error at once
    throw PluginError("plugin library " + abs.string() + " " + u.reason);
  }
}

bool Registry::has(const std::string& name) const {
  for (auto& p : plugins_)
    if (p.info.name == name) return true;
  return false;
}

const LoadedPlugin& Registry::get(const std::string& name) const {
  for (auto& p : plugins_)
    if (p.info.name == name) return p;
  if (auto problem = name_problem(name); !problem.empty()) throw PluginError(problem);
  for (auto& s : skipped_)
    if (may_hold(s, name))
      throw PluginError("plugin '" + name + "' is unavailable: its library " + s.file + " was skipped: it " + s.reason);
  std::string cat = name.substr(0, name.find('/'));
  std::vector<std::string> known;
  for (auto* p : category(cat)) known.push_back(p->info.name);
  std::string skipped;
  for (auto& s : skipped_) skipped += (skipped.empty() ? "" : "; ") + s.file + " " + s.reason;
  throw PluginError("unknown plugin '" + name + "'; known " + cat + " plugins: " + list_or_none(known) +
                    (skipped.empty() ? "" : " (skipped, unloadable: " + skipped + ")"));
}

std::vector<const LoadedPlugin*> Registry::all() const {
  std::vector<const LoadedPlugin*> out;
  for (auto& p : plugins_) out.push_back(&p);
  std::sort(out.begin(), out.end(), [](auto* a, auto* b) { return a->info.name < b->info.name; });
  return out;
}

std::vector<const LoadedPlugin*> Registry::category(const std::string& c) const {
  std::vector<const LoadedPlugin*> out;
  for (auto* p : all())
    if (p->info.category == c) out.push_back(p);
  return out;
}

std::unique_ptr<Component> Registry::create(const std::string& name) const {
  const LoadedPlugin& lp = get(name);
  std::unique_ptr<Component> c;
  try {
    c = lp.info.create();
  } catch (const std::exception& e) {  // a throwing constructor: say whose
    throw PluginError(name + ": " + e.what() + " (creating the component, " + lp.library + ")");
  }
  if (!c) throw PluginError("plugin '" + name + "' (" + get(name).library + ") returned no component");
  return c;
}

Registry& default_registry() {
  static Registry reg;
  static std::once_flag once;
  // A failed scan throws out of call_once and is retried on the next call.
  std::call_once(once, [] {
    Registry r;
    r.scan(Registry::default_search_paths());
    reg = std::move(r);
  });
  return reg;
}

}  // namespace grainlab
