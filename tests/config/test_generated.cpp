// The committed generated files match what the real plugins declare, and every shipped
// experiment validates against them. Needs the real plugins (built before this test).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <grainlab/experiment.hpp>
#include <grainlab/registry.hpp>
#include <sstream>

#include "listing.hpp"

using namespace grainlab;
namespace fs = std::filesystem;

namespace {
const Registry& real_plugins() {
  static Registry r = [] {
    Registry x;
    x.scan({GRAINLAB_TEST_PLUGIN_DIR});
    return x;
  }();
  return r;
}
std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
const fs::path kSource = GRAINLAB_SOURCE_DIR;
}  // namespace

TEST(Generated, RealPluginsArePresent) {
  ASSERT_FALSE(real_plugins().all().empty()) << "no plugins in " << GRAINLAB_TEST_PLUGIN_DIR;
}

TEST(Generated, CommittedSchemaMatchesThePlugins) {
  auto text = slurp(kSource / "schemas" / "experiment.schema.json");
  ASSERT_FALSE(text.empty()) << "schemas/experiment.schema.json is missing";
  json committed = json::parse(text), generated = experiment_schema(real_plugins());
  json patch = json::diff(committed, generated);  // what turns the committed into the generated
  std::string first;
  for (std::size_t i = 0; i < patch.size() && i < 5; ++i) first += "\n  " + patch[i].dump().substr(0, 300);
  EXPECT_TRUE(patch.empty()) << patch.size() << " difference(s), first:" << first
                             << "\nregenerate: grainlab schema > schemas/experiment.schema.json";
}

TEST(Generated, CommittedPluginDocsMatchThePlugins) {
  std::istringstream committed(slurp(kSource / "docs" / "plugins.md")), generated(cli::plugins_markdown(real_plugins()));
  std::string a, b;
  for (int line = 1;; ++line) {
    bool more_a = static_cast<bool>(std::getline(committed, a)), more_b = static_cast<bool>(std::getline(generated, b));
    if (!more_a && !more_b) break;
    if (more_a != more_b || a != b) {
      ADD_FAILURE() << "docs/plugins.md differs at line " << line << ":\n  committed: " << (more_a ? a : "(end)")
                    << "\n  generated: " << (more_b ? b : "(end)")
                    << "\nregenerate: grainlab plugins --markdown > docs/plugins.md";
      break;
    }
  }
}

TEST(Generated, ShippedExperimentsValidate) {
  fs::path dir = kSource / "apps" / "experiments";
  if (!fs::is_directory(dir)) return;
  for (auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() != ".json" && e.path().extension() != ".xml") continue;
    json doc = load_document(e.path().string());
    for (auto& m : validate_experiment(doc, real_plugins())) ADD_FAILURE() << e.path().filename() << ": " << m;
  }
}

TEST(Generated, PluginListingJson) {
  json j = cli::plugins_json(real_plugins());
  ASSERT_EQ(j.size(), real_plugins().all().size());
  for (auto& p : j) {
    EXPECT_TRUE(fs::exists(p["library"].get<std::string>()));
    EXPECT_EQ(p["name"].get<std::string>().rfind(p["category"].get<std::string>() + "/", 0), 0u);
    for (auto& q : p["params"])
      for (auto k : {"name", "type", "unit", "default", "min", "max", "choices", "doc"}) EXPECT_TRUE(q.contains(k)) << k;
  }
}
