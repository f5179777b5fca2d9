// Where plugins are looked for. Only declared places: GRAINLAB_PLUGIN_PATH, the folder next
// to the running core library (<prefix>/lib/grainlab/plugins once installed), the one next
// to the executable, and the build tree's plugin folder only while the running core library
// is the build tree's own: an installed copy must not pick up whatever a build left behind.
#include <boost/dll/runtime_symbol_info.hpp>
#include <boost/filesystem.hpp>
#include <cstdlib>

#include "grainlab/registry.hpp"

namespace fs = boost::filesystem;

namespace grainlab {
namespace {

// Is `file` inside `dir` (both resolved, so symlinks and ../ do not fool the test)?
bool inside(const fs::path& file, const fs::path& dir) {
  boost::system::error_code ec1, ec2;
  const fs::path f = fs::weakly_canonical(file, ec1), d = fs::weakly_canonical(dir, ec2);
  if (ec1 || ec2 || d.empty()) return false;
  auto fi = f.begin();
  for (auto di = d.begin(); di != d.end(); ++di, ++fi)
    if (fi == f.end() || *fi != *di) return false;
  return true;
}

}  // namespace

std::vector<std::string> Registry::search_paths(const char* env, const std::string& core_library,
                                                const std::string& executable) {
  std::vector<std::string> dirs;
  if (env) {
    const std::string s = env;
    std::size_t start = 0;
    while (start <= s.size()) {
      std::size_t end = s.find(':', start);
      if (end == std::string::npos) end = s.size();
      if (end > start) dirs.push_back(s.substr(start, end - start));
      start = end + 1;
    }
  }
  if (!core_library.empty() && inside(core_library, GRAINLAB_BUILD_TREE)) dirs.push_back(GRAINLAB_BUILD_PLUGIN_DIR);
  if (!core_library.empty())
    dirs.push_back((fs::path(core_library).parent_path() / "grainlab" / "plugins").string());
  if (!executable.empty())
    dirs.push_back((fs::path(executable).parent_path().parent_path() / "lib" / "grainlab" / "plugins").string());
  return dirs;
}

std::vector<std::string> Registry::default_search_paths() {
  boost::system::error_code ec1, ec2;
  const auto core = boost::dll::this_line_location(ec1);  // this function is in the core library
  const auto exe = boost::dll::program_location(ec2);
  return search_paths(std::getenv("GRAINLAB_PLUGIN_PATH"), ec1 ? "" : core.string(), ec2 ? "" : exe.string());
}

}  // namespace grainlab
