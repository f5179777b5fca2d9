// Plugin loading: the good probe, and each way a plugin library can be wrong.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <vector>
#include <grainlab/errors.hpp>
#include <grainlab/registry.hpp>

#include "test_util.hpp"

using namespace grainlab;
using cfgtest::plugin_case;

namespace {
std::string plugin_error(const std::vector<std::string>& dirs) {
  Registry r;
  try {
    r.scan(dirs);
  } catch (const PluginError& e) {
    return e.what();
  }
  return "";
}
#define EXPECT_HAS(text, part) EXPECT_NE(std::string(text).find(part), std::string::npos) << (text)
}  // namespace

TEST(Registry, LoadsTheProbe) {
  Registry r;
  r.scan({"/nonexistent/dir", plugin_case("good")});  // missing dirs are skipped
  ASSERT_TRUE(r.has("sink/config_probe"));
  auto& p = r.get("sink/config_probe");
  EXPECT_EQ(p.info.category, "sink");
  EXPECT_EQ(p.info.version, "0.3");
  EXPECT_EQ(p.info.params.size(), 10u);
  EXPECT_EQ(p.library, plugin_case("good") + "/libgrainlab_probe.so");
  auto c = r.create("sink/config_probe");
  EXPECT_NE(dynamic_cast<Sink*>(c.get()), nullptr);  // the component crosses as a Sink
  EXPECT_EQ(r.category("sink").size(), 1u);
  EXPECT_TRUE(r.category("drag").empty());
  EXPECT_EQ(r.all().size(), 1u);
}

TEST(Registry, UnknownNameListsKnownOnesOfTheCategory) {
  auto& r = cfgtest::probe_registry();
  try {
    r.get("sink/nope");
    FAIL();
  } catch (const PluginError& e) {
    EXPECT_HAS(e.what(), "unknown plugin 'sink/nope'; known sink plugins: sink/config_probe");
  }
  try {
    r.get("drag/gidaspow");
    FAIL();
  } catch (const PluginError& e) {
    EXPECT_HAS(e.what(), "known drag plugins: (none)");
  }
  EXPECT_THROW(r.create("contact/none"), PluginError);
}

TEST(Registry, MalformedNameOrUnknownCategory) {
  auto& r = cfgtest::probe_registry();
  for (std::string bad : {"probe", "/x", "sink/", "a/b/c"}) {
    try {
      r.get(bad);
      FAIL() << bad;
    } catch (const PluginError& e) {
      EXPECT_HAS(e.what(), "is not of the form 'category/name'");
      EXPECT_HAS(e.what(), "contact, drag, fluid, servo, sink, generator");
    }
  }
  try {
    r.get("weather/rain");
    FAIL();
  } catch (const PluginError& e) {
    EXPECT_HAS(e.what(), "unknown category 'weather'");
  }
}

TEST(Registry, AbiMismatchIsRefused) {
  std::string e = plugin_error({plugin_case("abi")});
  EXPECT_HAS(e, plugin_case("abi") + "/libgrainlab_future.so");
  EXPECT_HAS(e, "ABI " + std::to_string(kAbiVersion + 41));
  EXPECT_HAS(e, "this grainlab has ABI " + std::to_string(kAbiVersion));
  EXPECT_HAS(e, "rebuild the plugin against this grainlab");
}

TEST(Registry, MissingSymbols) {
  std::string e = plugin_error({plugin_case("noabi")});
  EXPECT_HAS(e, plugin_case("noabi") + "/libgrainlab_no_abi.so");
  EXPECT_HAS(e, "'grainlab_abi'");
  e = plugin_error({plugin_case("nofactory")});
  EXPECT_HAS(e, plugin_case("nofactory") + "/libgrainlab_no_factory.so");
  EXPECT_HAS(e, "'grainlab_plugin'");
}

TEST(Registry, TwoPluginsWithOneName) {
  std::string e = plugin_error({plugin_case("dup")});
  EXPECT_HAS(e, "two plugins are named 'sink/config_probe'");
  EXPECT_HAS(e, plugin_case("dup") + "/libgrainlab_probe_a.so");
  EXPECT_HAS(e, plugin_case("dup") + "/libgrainlab_probe_b.so");
  // Loading the same file twice explicitly is the same conflict.
  Registry r;
  r.load_library(plugin_case("good") + "/libgrainlab_probe.so");
  EXPECT_THROW(r.load_library(plugin_case("good") + "/libgrainlab_probe.so"), PluginError);
}

TEST(Registry, PluginDeclaringABadName) {
  std::string e = plugin_error({plugin_case("badname")});
  EXPECT_HAS(e, "libgrainlab_flat.so");
  EXPECT_HAS(e, "'flatname' is not of the form 'category/name'");
  e = plugin_error({plugin_case("badcat")});
  EXPECT_HAS(e, "libgrainlab_weird.so");
  EXPECT_HAS(e, "unknown category 'weather'");
}

TEST(Registry, EarlierDirectoryShadowsLaterOne) {
  Registry r;
  r.scan({plugin_case("good"), plugin_case("shadow"), plugin_case("good")});
  ASSERT_EQ(r.all().size(), 1u);
  EXPECT_EQ(r.get("sink/config_probe").library, plugin_case("good") + "/libgrainlab_probe.so");
}

TEST(Registry, NotALibrary) {
  std::string bogus = cfgtest::temp_file("libgrainlab_bogus.so", "not an ELF file");
  Registry r;
  try {
    r.load_library(bogus);
    FAIL();
  } catch (const PluginError& e) {
    EXPECT_HAS(e.what(), "plugin library " + bogus + " is too short for an ELF header");
  }
}

TEST(Registry, SearchPathOrder) {
  const char* old = std::getenv("GRAINLAB_PLUGIN_PATH");
  std::string saved = old ? old : "";
  setenv("GRAINLAB_PLUGIN_PATH", "/first:/second::", 1);
  auto dirs = Registry::default_search_paths();
  if (old) setenv("GRAINLAB_PLUGIN_PATH", saved.c_str(), 1); else unsetenv("GRAINLAB_PLUGIN_PATH");
  ASSERT_GE(dirs.size(), 4u);
  EXPECT_EQ(dirs[0], "/first");
  EXPECT_EQ(dirs[1], "/second");
  EXPECT_EQ(dirs[2], GRAINLAB_TEST_PLUGIN_DIR);  // the build tree
  EXPECT_NE(dirs.back().find("lib/grainlab/plugins"), std::string::npos);
  EXPECT_EQ(Registry::categories().size(), 6u);
}

// A truncated plugin (a copy cut short) used to kill every command with SIGBUS inside the
// loader; its ELF headers are checked first: a PluginError naming the file, no crash.
TEST(Registry, TruncatedLibraryIsRefusedBeforeLoading) {
  const auto dir = std::filesystem::temp_directory_path() / ("grainlab_trunc_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto good = std::filesystem::path(plugin_case("good")) / "libgrainlab_probe.so";
  const auto size = std::filesystem::file_size(good);
  {
    std::ifstream in(good, std::ios::binary);
    std::vector<char> bytes(size / 2);
    in.read(bytes.data(), std::streamsize(bytes.size()));
    std::ofstream(dir / "libgrainlab_probe.so", std::ios::binary).write(bytes.data(), std::streamsize(bytes.size()));
  }
  std::string e = plugin_error({dir.string()});
  EXPECT_HAS(e, (dir / "libgrainlab_probe.so").string() + " is truncated");
  std::ofstream(dir / "libgrainlab_probe.so", std::ios::binary) << "not a library";
  e = plugin_error({dir.string()});
  EXPECT_HAS(e, "is too short for an ELF header");
  std::filesystem::remove_all(dir);
}
