#pragma once
// Helpers shared by the config tests.
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <grainlab/registry.hpp>

namespace cfgtest {

inline std::string plugin_case(const std::string& c) { return std::string(GRAINLAB_CONFIG_TEST_PLUGINS) + "/" + c; }

// A registry holding only the test probe (sink/config_probe): stable declarations.
inline const grainlab::Registry& probe_registry() {
  static grainlab::Registry reg = [] {
    grainlab::Registry r;
    r.scan({plugin_case("good")});
    return r;
  }();
  return reg;
}

inline bool has_message(const std::vector<std::string>& errs, const std::string& ptr, const std::string& part) {
  for (auto& e : errs)
    if (e.rfind(ptr + ": ", 0) == 0 && e.find(part) != std::string::npos) return true;
  return false;
}

inline std::string temp_file(const std::string& name, const std::string& text) {
  auto dir = std::filesystem::temp_directory_path() / ("grainlab_config_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  auto p = (dir / name).string();
  std::ofstream(p) << text;
  return p;
}

}  // namespace cfgtest
