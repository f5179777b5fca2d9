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
void restore_state(const json& checkpoint, SimState& s);

}  // namespace grainlab::detail
