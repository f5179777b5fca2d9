// The grainlab executable: exit codes (0 ok, 2 bad input, 1 run failure), messages,
// convert round trip, listings. Runs bin/grainlab with only the test probe on the path
// plus the build tree's real plugins.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <vector>
#include <grainlab/experiment.hpp>
#include <grainlab/version.hpp>

#include "test_util.hpp"

using grainlab::json;

namespace {
struct Result {
  int code;
  std::string out;
};

// Runs grainlab with `args` and GRAINLAB_PLUGIN_PATH=`path`, stdout and stderr together.
Result grainlab_with_path(const std::string& args, const std::string& path) {
  std::string cmd = "GRAINLAB_PLUGIN_PATH=" + path + " " GRAINLAB_BINARY_DIR "/bin/grainlab " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  while (std::size_t n = fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

// The same with the test plugins of one case (tests/config/CMakeLists.txt).
Result grainlab_cli(const std::string& args, const std::string& plugin_case = "good") {
  return grainlab_with_path(args, cfgtest::plugin_case(plugin_case));
}

std::string doc_text(int max_steps) {
  return R"({"experiment": "cli", "materials": {"sand": {"E": 1e7, "nu": 0.3, "density": 2650}},
    "dem": {"dt": 1e-6},
    "components": [{"id": "probe", "plugin": "sink/config_probe", "params": {"E": 1}, "every": {"steps": 1}}],
    "stages": [{"name": "s", "components": ["probe"], "until": {"steps": 20}, "max_steps": )" +
         std::to_string(max_steps) + "}]}";
}
#define EXPECT_HAS(text, part) EXPECT_NE((text).find(part), std::string::npos) << (text)
}  // namespace

TEST(Cli, Version) {
  auto r = grainlab_cli("--version");
  EXPECT_EQ(r.code, 0);
  EXPECT_HAS(r.out, std::string("grainlab ") + grainlab::kVersion + " (git " + grainlab::git_revision());
}

TEST(Cli, BadArgumentsAreBadInput) {
  EXPECT_EQ(grainlab_cli("").code, 2);
  EXPECT_EQ(grainlab_cli("validate").code, 2);
  EXPECT_EQ(grainlab_cli("run x.json --threads -3").code, 2);
  EXPECT_EQ(grainlab_cli("--help").code, 0);
}

TEST(Cli, ValidateGoodAndBad) {
  auto f = cfgtest::temp_file("cli.json", doc_text(100));
  auto r = grainlab_cli("validate " + f);
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_HAS(r.out, "valid (1 components, 1 stages)");
  r = grainlab_cli("validate " + f + " --set /dem/dt=-1 --set /components/0/params/mu_s=9");
  EXPECT_EQ(r.code, 2);
  EXPECT_HAS(r.out, "error: " + f + ": /dem/dt: must be > 0 (got -1)");
  EXPECT_HAS(r.out, "error: " + f + ": /components/0/params/mu_s: must be >= 0 and <= 2 (got 9)");
  r = grainlab_cli("validate " + f + " --print --set /components/0/params/count=7");
  ASSERT_EQ(r.code, 0) << r.out;
  json resolved = json::parse(r.out);
  EXPECT_EQ(resolved["components"][0]["params"]["count"], 7);
  EXPECT_EQ(resolved["components"][0]["params"]["mode"], "fast");  // defaults recorded
}

TEST(Cli, PluginErrorsAreBadInput) {
  auto f = cfgtest::temp_file("cli.json", doc_text(100));
  auto r = grainlab_cli("validate " + f, "abi");
  EXPECT_EQ(r.code, 2);
  EXPECT_HAS(r.out, "rebuild the plugin against this grainlab");
}

TEST(Cli, RunFailureAndSuccess) {
  auto f = cfgtest::temp_file("cli.json", doc_text(5));  // 5 < 20 steps: the stage fails
  auto out = std::filesystem::path(f).parent_path() / "cli_out";
  auto r = grainlab_cli("run " + f + " -q --out " + out.string());
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_HAS(r.out, "run failed:");
  auto g = cfgtest::temp_file("cli_ok.json", doc_text(100));
  r = grainlab_cli("run " + g + " -q --out " + out.string());
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(std::filesystem::exists(out / "results.h5"));
}

TEST(Cli, ConvertRoundTrip) {
  auto f = cfgtest::temp_file("conv.json", doc_text(100));
  auto x = std::filesystem::path(f).replace_extension(".xml").string();
  auto back = std::filesystem::path(f).replace_filename("conv_back.json").string();
  EXPECT_EQ(grainlab_cli("convert " + f + " " + x).code, 0);
  EXPECT_EQ(grainlab_cli("convert " + x + " " + back).code, 0);
  EXPECT_EQ(grainlab::load_document(back), json::parse(doc_text(100)));
  EXPECT_EQ(grainlab_cli("convert " + f + " out.yaml").code, 2);
}

TEST(Cli, Listings) {
  auto r = grainlab_cli("plugins --json");
  ASSERT_EQ(r.code, 0) << r.out;
  bool probe = false;
  for (auto& p : json::parse(r.out)) probe = probe || p["name"] == "sink/config_probe";
  EXPECT_TRUE(probe);
  r = grainlab_cli("schema");
  ASSERT_EQ(r.code, 0);
  EXPECT_EQ(json::parse(r.out)["additionalProperties"], false);
  r = grainlab_cli("plugins --markdown");
  EXPECT_EQ(r.code, 0);
  EXPECT_HAS(r.out, "### sink/config_probe (version 0.3)");
}

// A truncated copy of a real plugin and random bytes named like a plugin, in the search
// path: every command still works and warns once per file, naming it and why; only an
// experiment asking for the broken plugin fails, exit 2, naming the plugin, file and reason.
// (They used to stop every command: a SIGBUS, then "plugin library ... is truncated".)
TEST(Cli, BrokenPluginLibrariesAreSkippedWithAWarning) {
  const auto dir = std::filesystem::path(cfgtest::temp_file("x", "")).parent_path() / "broken_plugins";
  std::filesystem::create_directories(dir);
  const auto real = std::filesystem::path(GRAINLAB_TEST_PLUGIN_DIR) / "libgrainlab_contact_hertz_mindlin.so";
  {
    std::ifstream in(real, std::ios::binary);
    std::vector<char> half(std::filesystem::file_size(real) / 2);
    in.read(half.data(), std::streamsize(half.size()));
    std::ofstream(dir / "libgrainlab_contact_broken.so", std::ios::binary).write(half.data(), std::streamsize(half.size()));
    std::string junk(3000, '\0');
    unsigned x = 7;
    for (auto& c : junk) c = char((x = x * 1103515245u + 12345u) >> 16);
    std::ofstream(dir / "libgrainlab_junk.so", std::ios::binary) << junk;
  }
  const std::string path = dir.string() + ":" + cfgtest::plugin_case("good");
  const std::string warn_junk = "warning: skipping plugin library " + (dir / "libgrainlab_junk.so").string() +
                                ": it is not an ELF file; rebuild or remove it";
  const std::string warn_trunc =
      "warning: skipping plugin library " + (dir / "libgrainlab_contact_broken.so").string() + ": it is truncated";
  auto r = grainlab_with_path("plugins", path);
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_HAS(r.out, warn_junk);
  EXPECT_HAS(r.out, warn_trunc);
  EXPECT_HAS(r.out, "contact/hertz_mindlin");  // the real plugins are listed
  auto f = cfgtest::temp_file("cli.json", doc_text(100));
  r = grainlab_with_path("validate " + f, path);
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_HAS(r.out, "valid (1 components, 1 stages)");
  EXPECT_HAS(r.out, warn_junk);
  json doc = json::parse(doc_text(100));
  doc["components"].push_back({{"id", "c"}, {"plugin", "contact/broken"}});
  doc["stages"][0]["components"].push_back("c");
  auto b = cfgtest::temp_file("needs_broken.json", doc.dump());
  const std::string needed = "error: " + b + ": /components/1/plugin: plugin 'contact/broken' is unavailable: its library " +
                             (dir / "libgrainlab_contact_broken.so").string() + " was skipped: it is truncated";
  r = grainlab_with_path("validate " + b, path);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_HAS(r.out, needed);
  r = grainlab_with_path("run -q " + b + " --out " + (dir / "out").string(), path);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_HAS(r.out, needed);
  std::filesystem::remove_all(dir);
}

// A plugin whose constructor or setup throws is named in the message.
TEST(Cli, AThrowingPluginIsNamed) {
  auto f = cfgtest::temp_file("cli.json", doc_text(100));
  auto out = std::filesystem::path(f).parent_path() / "throw_out";
  auto r = grainlab_cli("run -q " + f + " --out " + out.string(), "throwsetup");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_HAS(r.out, "run failed: sink/config_probe: the probe's setup failed (setting up component 'probe')");
  r = grainlab_cli("run -q " + f + " --out " + out.string(), "throwctor");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_HAS(r.out, "error: sink/config_probe: the probe's constructor failed (creating the component, ");
}
