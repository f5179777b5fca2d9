// The sweep summary table and summary.json, from the variants' status.json and results.h5.
#include "sweep_summary.hpp"

#include <cstdio>
#include <iostream>

#include "results_peek.hpp"
#include "sweep_files.hpp"

namespace grainlab::cli {

json summary_rows(const fs::path& dir, const json& manifest, const std::map<long, std::string>& queue_states) {
  json rows = json::array();
  for (const auto& v : manifest.at("variants")) {
    const fs::path folder = dir / v.at("folder").get<std::string>();
    const json st = read_json_or_null(folder / "status.json");
    json row = {{"index", v.at("index")}, {"label", v.at("label")}, {"folder", v.at("folder")}};
    if (!st.is_object()) {
      auto q = queue_states.find(v.at("index").get<long>());
      row["state"] = q == queue_states.end() ? std::string("pending/running") : "pending/running (" + q->second + ")";
      row["exit_code"] = nullptr;
      rows.push_back(row);
      continue;
    }
    const int code = st.value("exit_code", -1);
    const bool stale = st.value("doc_hash", "") != v.at("doc_hash");
    row["state"] = code == 0 ? (stale ? "stale (document changed)" : "done")
                             : (st.value("interrupted", false) ? "interrupted" : "failed");
    for (const char* k : {"exit_code", "signal", "wall_seconds", "max_rss_bytes", "host", "message"})
      if (st.contains(k)) row[k] = st[k];
    const json res = peek_results((folder / "results.h5").string());
    if (res.is_object()) {
      row["steps"] = res["steps"];
      row["end"] = res["end"];
    }
    rows.push_back(row);
  }
  return rows;
}

void print_summary(const json& rows) {
  std::size_t w = 7;
  for (const auto& r : rows) w = std::max(w, r.at("label").get<std::string>().size());
  std::printf("%-*s  %-16s %4s %9s %11s  %s\n", int(w), "variant", "state", "exit", "wall s", "max RSS MB", "message");
  for (const auto& r : rows) {
    std::string code = r.value("exit_code", json()).is_number() ? std::to_string(r["exit_code"].get<int>()) : "-";
    char wall[32] = "-", rss[32] = "-";
    if (r.contains("wall_seconds")) std::snprintf(wall, sizeof wall, "%.1f", r["wall_seconds"].get<double>());
    if (r.contains("max_rss_bytes")) std::snprintf(rss, sizeof rss, "%.1f", r["max_rss_bytes"].get<double>() / 1048576.0);
    std::printf("%-*s  %-16s %4s %9s %11s  %s\n", int(w), r["label"].get<std::string>().c_str(),
                r["state"].get<std::string>().c_str(), code.c_str(), wall, rss, r.value("message", "").c_str());
  }
  std::fflush(stdout);
}

void write_summary(const fs::path& dir, const json& manifest, const json& rows) {
  write_json_atomic(dir / "summary.json",
                    {{"name", manifest.at("name")}, {"reference", manifest.value("reference", json())},
                     {"written", utc_now()}, {"variants", rows}});
}

int summary_exit_code(const json& rows) {
  bool pending = false;
  for (const auto& r : rows) {
    const std::string s = r.at("state");
    if (s == "failed" || s == "interrupted") return 1;
    if (s != "done") pending = true;
  }
  return pending ? 3 : 0;
}

}  // namespace grainlab::cli
