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
// What scanning `dirs` skipped, one "FILE REASON" per line.
std::string skipped(const std::vector<std::string>& dirs) {
  Registry r;
  r.scan(dirs);
  std::string out;
  for (auto& s : r.skipped()) out += s.file + " " + s.reason + "\n";
  return out;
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

// A library that is no usable plugin is skipped with its reason (it used to stop every
// command); the reason names the fix.
TEST(Registry, AbiMismatchIsSkipped) {
  std::string e = skipped({plugin_case("abi")});
  EXPECT_HAS(e, plugin_case("abi") + "/libgrainlab_future.so was built for grainlab ABI " +
                    std::to_string(kAbiVersion + 41));
  EXPECT_HAS(e, "this grainlab has ABI " + std::to_string(kAbiVersion));
  EXPECT_HAS(e, "rebuild the plugin against this grainlab");
  EXPECT_EQ(plugin_error({plugin_case("abi")}), "");  // no error: nothing asked for it
}

TEST(Registry, MissingSymbolsAreSkipped) {
  std::string e = skipped({plugin_case("noabi")});
  EXPECT_HAS(e, plugin_case("noabi") + "/libgrainlab_no_abi.so lacks the symbol 'grainlab_abi'");
  e = skipped({plugin_case("nofactory")});
  EXPECT_HAS(e, plugin_case("nofactory") + "/libgrainlab_no_factory.so lacks the symbol 'grainlab_plugin'");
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

TEST(Registry, PluginDeclaringABadNameIsSkipped) {
  std::string e = skipped({plugin_case("badname")});
  EXPECT_HAS(e, "libgrainlab_flat.so declares a bad name: plugin name 'flatname' is not of the form 'category/name'");
  e = skipped({plugin_case("badcat")});
  EXPECT_HAS(e, "libgrainlab_weird.so declares a bad name");
  EXPECT_HAS(e, "unknown category 'weather'");
}

TEST(Registry, EarlierDirectoryShadowsLaterOne) {
  Registry r;
  r.scan({plugin_case("good"), plugin_case("shadow"), plugin_case("good")});
  ASSERT_EQ(r.all().size(), 1u);
  EXPECT_EQ(r.get("sink/config_probe").library, plugin_case("good") + "/libgrainlab_probe.so");
}

TEST(Registry, NotALibraryAskedForByPath) {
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
  EXPECT_EQ(dirs[2], GRAINLAB_TEST_PLUGIN_DIR);  // this test's core library is the build tree's
  EXPECT_NE(dirs.back().find("lib/grainlab/plugins"), std::string::npos);
  EXPECT_EQ(Registry::categories().size(), 6u);
}

// The build tree's plugin folder is searched only by a core library inside the build tree:
// an installed copy (it used to have the build folder compiled in) searches its own prefix.
TEST(Registry, AnInstalledCoreDoesNotSearchTheBuildTree) {
  auto dirs = Registry::search_paths(nullptr, "/opt/gl/lib/libgrainlab_core.so.0", "/opt/gl/bin/grainlab");
  ASSERT_EQ(dirs.size(), 2u);
  EXPECT_EQ(dirs[0], "/opt/gl/lib/grainlab/plugins");
  EXPECT_EQ(dirs[1], "/opt/gl/lib/grainlab/plugins");  // from the executable: the same prefix
  dirs = Registry::search_paths("/mine", GRAINLAB_BINARY_DIR "/framework/libgrainlab_core.so.0", "");
  ASSERT_EQ(dirs.size(), 3u);
  EXPECT_EQ(dirs[0], "/mine");
  EXPECT_EQ(dirs[1], GRAINLAB_TEST_PLUGIN_DIR);
  // a sibling folder whose name starts like the build folder's is not inside it
  dirs = Registry::search_paths(nullptr, GRAINLAB_BINARY_DIR "-copy/framework/libgrainlab_core.so.0", "");
  ASSERT_EQ(dirs.size(), 1u);
  EXPECT_EQ(dirs[0], GRAINLAB_BINARY_DIR "-copy/framework/grainlab/plugins");
}

namespace {
// A folder holding a truncated copy of the probe (named as grainlab_add_plugin would name
// sink/config_probe's library) and random bytes named like a plugin.
std::filesystem::path broken_folder(const std::string& tag) {
  const auto dir = std::filesystem::temp_directory_path() / ("grainlab_broken_" + tag + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto good = std::filesystem::path(plugin_case("good")) / "libgrainlab_probe.so";
  std::ifstream in(good, std::ios::binary);
  std::vector<char> bytes(std::filesystem::file_size(good) / 2);
  in.read(bytes.data(), std::streamsize(bytes.size()));
  std::ofstream(dir / "libgrainlab_sink_config_probe.so", std::ios::binary).write(bytes.data(), std::streamsize(bytes.size()));
  std::string junk(4096, '\0');
  unsigned x = 12345;
  for (auto& c : junk) c = char((x = x * 1103515245u + 12345u) >> 16);
  std::ofstream(dir / "libgrainlab_junk.so", std::ios::binary) << junk;
  return dir;
}
}  // namespace

// A truncated plugin (a copy cut short) used to kill every command with SIGBUS inside the
// loader; then it was refused, which stopped every command. Now it is skipped, and an error
// only where its plugin is asked for: naming the plugin, the file and the reason.
TEST(Registry, TruncatedAndJunkLibrariesAreSkippedAndNamedWhenNeeded) {
  const auto dir = broken_folder("reg");
  Registry r;
  r.scan({dir.string(), plugin_case("good")});
  ASSERT_EQ(r.skipped().size(), 2u);
  EXPECT_HAS(r.skipped()[0].file, "libgrainlab_junk.so");
  EXPECT_EQ(r.skipped()[0].reason, "is not an ELF file; rebuild or remove it");
  EXPECT_HAS(r.skipped()[1].reason, "is truncated");
  EXPECT_TRUE(r.has("sink/config_probe"));  // found in the later folder
  Registry only_broken;
  only_broken.scan({dir.string()});
  try {
    only_broken.get("sink/config_probe");
    FAIL();
  } catch (const PluginError& e) {
    EXPECT_HAS(e.what(), "plugin 'sink/config_probe' is unavailable: its library " +
                             (dir / "libgrainlab_sink_config_probe.so").string() + " was skipped: it is truncated");
  }
  try {
    only_broken.get("contact/other");
    FAIL();
  } catch (const PluginError& e) {
    EXPECT_HAS(e.what(), "unknown plugin 'contact/other'; known contact plugins: (none) (skipped, unloadable: ");
    EXPECT_HAS(e.what(), (dir / "libgrainlab_junk.so").string() + " is not an ELF file");
  }
  // asked for by path, a broken library is an error at once
  try {
    Registry r2;
    r2.load_library((dir / "libgrainlab_junk.so").string());
    FAIL();
  } catch (const PluginError& e) {
    EXPECT_HAS(e.what(), "plugin library " + (dir / "libgrainlab_junk.so").string() + " is not an ELF file");
  }
  std::filesystem::remove_all(dir);
}

// A factory that throws is reported with the plugin's name.
TEST(Registry, AThrowingFactoryIsNamed) {
  Registry r;
  r.scan({plugin_case("throwctor")});
  try {
    r.create("sink/config_probe");
    FAIL();
  } catch (const PluginError& e) {
    EXPECT_HAS(e.what(), "sink/config_probe: the probe's constructor failed (creating the component, " +
                             plugin_case("throwctor") + "/libgrainlab_probe.so)");
  }
}
