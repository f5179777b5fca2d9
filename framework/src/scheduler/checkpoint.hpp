#pragma once
// Checkpoints: the whole state at a stage end (or on request), CBOR-encoded, written
// atomically. Resuming rebuilds the scene from the graph stored inside, then this state.
#include <cstdint>
#include <string>
#include <vector>

#include "grainlab/params.hpp"
#include "grainlab/state.hpp"

namespace grainlab::detail {

struct Checkpoint {
  const SimState* state = nullptr;
  std::size_t next_stage = 0;  // the stage a resumed run starts with
  bool mid_stage = false;      // taken inside stage next_stage: resuming continues it
  std::int64_t stage_step = 0; // steps of that stage already done (mid_stage)
  double stage_t0 = 0;         // its start time (mid_stage)
  json history;                // DemEngine::save_history()
  json components;             // id -> Component::save()
  json config;                 // the resolved experiment
  json series_rows;            // /series group -> rows written by then (resume truncates)
  json schedule;               // id -> the component's interval state (last mark, coupling time)
  json fingerprint;            // the physics it was made with (fingerprint.hpp)
  std::string results_run_id;  // /meta/run_id of the results.h5 written alongside
};

// OutputError (exit 3) when the file cannot be written whole; the old one stays.
void write_checkpoint(const std::string& path, const Checkpoint& c);
void write_file_atomic(const std::string& path, const std::vector<std::uint8_t>& bytes);
json read_checkpoint(const std::string& path);
// CBOR as json::from_cbor reads it, with nesting bounded (cbor_reader.cpp).
json cbor_to_json(const std::vector<std::uint8_t>& bytes, const std::string& name);
// The checkpoint in `bytes` (CBOR with the format tag), `name` for messages.
json parse_checkpoint(const std::vector<std::uint8_t>& bytes, const std::string& name);
void restore_state(const json& checkpoint, SimState& s);
// Throws InputError unless everything else --resume reads is there with its type and size
// (checkpoint_check.cpp); call after restore_state (which checks the particles and walls).
void check_resume_fields(const json& checkpoint, std::size_t stage_count, std::size_t particles,
                         std::size_t wall_count, std::size_t phases);

}  // namespace grainlab::detail
