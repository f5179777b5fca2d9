// docs/metrics.md is written by hand (components write their metric names where they
// compute them; there is no declaration to generate it from). This keeps it complete: every
// metric name the sources write literally, metrics["name"] (or m["name"] where m is a
// state's metrics), must be in the table, as itself or under a pattern such as
// `fluid_force_<x,y,z>`.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

namespace fs = std::filesystem;

namespace {
std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}
}  // namespace

TEST(MetricsDoc, NamesEveryMetricTheSourcesWrite) {
  const fs::path root = GRAINLAB_SOURCE_DIR;
  const std::string doc = slurp(root / "docs" / "metrics.md");
  std::set<std::string> names, prefixes;
  const std::regex tick("`([A-Za-z0-9_<>,.* ]+)`");
  for (auto it = std::sregex_iterator(doc.begin(), doc.end(), tick); it != std::sregex_iterator(); ++it) {
    const std::string t = (*it)[1];
    const auto lt = t.find('<');
    if (lt != std::string::npos) prefixes.insert(t.substr(0, lt));
    else names.insert(t);
  }
  const std::regex direct(R"(metrics\["([A-Za-z0-9_]+)\"\])"), alias(R"(\bm\["([A-Za-z0-9_]+)\"\])");
  std::set<std::string> missing;
  std::size_t seen = 0;
  for (const char* dir : {"framework/src", "plugins"})
    for (const auto& e : fs::recursive_directory_iterator(root / dir)) {
      if (e.path().extension() != ".cpp" && e.path().extension() != ".hpp") continue;
      const std::string src = slurp(e.path());
      const bool aliased = src.find("auto& m = s.metrics") != std::string::npos;
      for (const auto* re : {&direct, &alias}) {
        if (re == &alias && !aliased) continue;
        for (auto it = std::sregex_iterator(src.begin(), src.end(), *re); it != std::sregex_iterator(); ++it) {
          const std::string n = (*it)[1];
          ++seen;
          bool ok = names.count(n) > 0;
          for (const auto& p : prefixes) ok = ok || (!p.empty() && n.rfind(p, 0) == 0);
          if (!ok) missing.insert(n + " (" + fs::relative(e.path(), root).string() + ")");
        }
      }
    }
  EXPECT_GT(seen, 40u) << "the scan found the writers";
  std::string list;
  for (const auto& m : missing) list += "\n  " + m;
  EXPECT_TRUE(missing.empty()) << "metrics written but not in docs/metrics.md:" << list;
}
