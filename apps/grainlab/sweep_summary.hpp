#pragma once
// The sweep's summary: one row per variant from its status.json and results.h5, printed as
// a table and written as DIR/summary.json.
#include <filesystem>
#include <map>
#include <string>

#include <grainlab/params.hpp>

namespace grainlab::cli {

namespace fs = std::filesystem;

// Rows {index, label, folder, state, exit_code, signal, wall_seconds, max_rss_bytes, message,
// steps, end: {axial_strain, q, u}}; state is done, failed, interrupted or pending/running
// (queue_states: Slurm array task id -> state, shown for variants without a status).
json summary_rows(const fs::path& dir, const json& manifest, const std::map<long, std::string>& queue_states = {});
void print_summary(const json& rows);
// DIR/summary.json
void write_summary(const fs::path& dir, const json& manifest, const json& rows);
// 0 all done, 1 any failed or interrupted, 3 some pending.
int summary_exit_code(const json& rows);

}  // namespace grainlab::cli
