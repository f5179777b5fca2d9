// The grainlab executable: exit codes (0 ok, 2 bad input, 1 run failure), messages,
// convert round trip, listings. Runs bin/grainlab with only the test probe on the path
// plus the build tree's real plugins.
#include <gtest/gtest.h>

#include <cstdio>
#include <grainlab/experiment.hpp>
#include <grainlab/version.hpp>

#include "test_util.hpp"

using grainlab::json;

namespace {
struct Result {
  int code;
  std::string out;
};

// Runs grainlab with `args`, stdout and stderr together.
Result grainlab_cli(const std::string& args, const std::string& plugin_case = "good") {
  std::string cmd = "GRAINLAB_PLUGIN_PATH=" + cfgtest::plugin_case(plugin_case) + " " GRAINLAB_BINARY_DIR "/bin/grainlab " +
                    args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  while (std::size_t n = fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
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
