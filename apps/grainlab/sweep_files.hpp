#pragma once
// The sweep output folder (docs/sweeps.md): DIR/sweep.json (the manifest), and per variant
// DIR/<folder>/{experiment.json, variant.json, status.json, log.txt, results.h5, ...}.
#include <filesystem>
#include <string>

#include <grainlab/params.hpp>
#include <grainlab/sweep.hpp>

namespace grainlab::cli {

namespace fs = std::filesystem;

// Writes DIR/name.tmp.<pid> then renames it over DIR/name: readers never see half a file.
void write_json_atomic(const fs::path& path, const json& value);
// The file's JSON, or null when it is missing or unreadable.
json read_json_or_null(const fs::path& path);
std::string utc_now();

// Writes the manifest and every variant's experiment.json and variant.json; keeps the
// slurm_jobs and created of an earlier manifest in DIR. Returns the manifest.
json write_sweep_folder(const fs::path& dir, const Sweep& sw, const std::string& base_file);
// DIR/sweep.json; InputError if it is not there.
json read_manifest(const fs::path& dir);

// A variant is done when its status.json says exit 0 for the same document hash.
bool variant_done(const fs::path& dir, const json& entry);
// Removes a variant folder's old outputs: everything but experiment.json and variant.json.
void clear_outputs(const fs::path& folder);

}  // namespace grainlab::cli
