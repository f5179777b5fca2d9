// The parts of a checkpoint that --resume reads besides the particles and walls
// (restore_state checks those): checked before any of it is used, so a damaged or foreign
// file is bad input naming the key (exit 2), not a library exception (exit 1), and no
// index read from it (a wall contact's wall, a phase) can point past an array.
#include <cmath>

#include "checkpoint.hpp"
#include "grainlab/errors.hpp"

namespace grainlab::detail {
namespace {

[[noreturn]] void damaged(const std::string& key, const std::string& what) {
  throw InputError("checkpoint: " + key + " " + what + "; the file is damaged or not from this grainlab");
}

const json& member(const json& j, const std::string& parent, const char* key) {
  if (!j.is_object() || !j.contains(key)) damaged(parent + key, "is missing");
  return j.at(key);
}

void finite_number(const json& v, const std::string& key) {
  if (!v.is_number() || !std::isfinite(v.get<double>())) damaged(key, "is not a finite number");
}

void number(const json& v, const std::string& key) {
  if (!v.is_number()) damaged(key, "is not a number");
}

void unsigned_integer(const json& v, const std::string& key) {
  if (!v.is_number_unsigned() && !(v.is_number_integer() && v.get<std::int64_t>() >= 0))
    damaged(key, "is not a whole number >= 0");
}

// One contact set of DemEngine::save_history: keys, and per history column one value per key.
void contact_set(const json& d, const std::string& key, bool walls, std::size_t wall_count) {
  const json& keys = member(d, key + "/", "keys");
  if (!keys.is_array()) damaged(key + "/keys", "is not an array");
  for (const auto& k : keys) {
    unsigned_integer(k, key + "/keys");
    if (walls && (k.get<std::uint64_t>() & 0xffffffffu) >= wall_count)
      damaged(key + "/keys", "names wall " + std::to_string(k.get<std::uint64_t>() & 0xffffffffu) + " of " +
                                 std::to_string(wall_count));
  }
  const json& hist = member(d, key + "/", "history");
  if (!hist.is_array()) damaged(key + "/history", "is not an array");
  for (std::size_t c = 0; c < hist.size(); ++c) {
    const std::string ck = key + "/history/" + std::to_string(c);
    if (!hist[c].is_array() || hist[c].size() != keys.size())
      damaged(ck, "does not hold one value per contact (" + std::to_string(keys.size()) + ")");
    for (const auto& v : hist[c]) finite_number(v, ck);
  }
}

// The neighbour list's reference positions (DemEngine::Impl::rebuild_saved_list): used only
// when x0 and wall_offset0 match the scene, and then the other arrays must too.
void saved_build(const json& b, std::size_t particles, std::size_t wall_count) {
  if (b.is_null()) return;
  if (!b.is_object()) damaged("history/build", "is not an object");
  auto array = [&](const char* k) -> const json& {
    const json& a = member(b, "history/build/", k);
    if (!a.is_array()) damaged(std::string("history/build/") + k, "is not an array");
    for (const auto& v : a) finite_number(v, std::string("history/build/") + k);
    return a;
  };
  if (array("x0").size() != particles || array("wall_offset0").size() != wall_count) return;  // rebuilt anew
  for (const char* k : {"y0", "z0"})
    if (array(k).size() != particles) damaged(std::string("history/build/") + k, "does not hold one value per particle");
  if (array("wall_displacement").size() != wall_count)
    damaged("history/build/wall_displacement", "does not hold one value per wall");
  const json& n = member(b, "history/build/", "builds_since_sort");
  if (!n.is_number_integer()) damaged("history/build/builds_since_sort", "is not a whole number");
}

}  // namespace

void check_resume_fields(const json& j, std::size_t stage_count, std::size_t particles, std::size_t wall_count,
                         std::size_t phases) {
  const json& next = member(j, "", "next_stage");
  unsigned_integer(next, "next_stage");
  if (next.get<std::uint64_t>() > stage_count)
    damaged("next_stage", "= " + next.dump() + " is past the experiment's " + std::to_string(stage_count) + " stages");
  if (j.contains("mid_stage")) {
    if (!j["mid_stage"].is_boolean()) damaged("mid_stage", "is not true or false");
    if (j["mid_stage"].get<bool>()) {
      if (next.get<std::uint64_t>() >= stage_count) damaged("next_stage", "names no stage to continue");
      unsigned_integer(member(j, "", "stage_step"), "stage_step");
      finite_number(member(j, "", "stage_t0"), "stage_t0");
    }
  }
  if (!member(j, "", "components").is_object()) damaged("components", "is not an object");
  if (j.contains("series_rows")) {
    if (!j["series_rows"].is_object()) damaged("series_rows", "is not an object");
    for (auto it = j["series_rows"].begin(); it != j["series_rows"].end(); ++it)
      unsigned_integer(it.value(), "series_rows/" + it.key());
  }
  if (j.contains("schedule")) {
    if (!j["schedule"].is_object()) damaged("schedule", "is not an object");
    for (auto it = j["schedule"].begin(); it != j["schedule"].end(); ++it) {
      const std::string k = "schedule/" + it.key();
      // (an interval that never fired has last = -inf: any number is fine here)
      number(member(it.value(), k + "/", "last"), k + "/last");
      number(member(it.value(), k + "/", "coupled_at"), k + "/coupled_at");
      const json& ph = member(it.value(), k + "/", "phase_last");
      if (!ph.is_array() || ph.size() != phases) damaged(k + "/phase_last", "does not hold " + std::to_string(phases) + " values");
      for (const auto& v : ph) number(v, k + "/phase_last");
    }
  }
  const json& h = member(j, "", "history");
  if (h.contains("columns")) {
    if (!h["columns"].is_array()) damaged("history/columns", "is not an array");
    for (const auto& c : h["columns"])
      if (!c.is_string()) damaged("history/columns", "holds a non-string");
  }
  contact_set(member(h, "history/", "pp"), "history/pp", false, wall_count);
  contact_set(member(h, "history/", "pw"), "history/pw", true, wall_count);
  if (h.contains("build")) saved_build(h["build"], particles, wall_count);
}

}  // namespace grainlab::detail
