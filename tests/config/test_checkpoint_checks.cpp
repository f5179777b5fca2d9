// What --resume reads from a checkpoint besides the particles is checked before use
// (check_resume_fields): each damage is an InputError naming the key. Before, a wall
// contact naming a wall past the scene, a schedule with fewer phases or saved neighbour-
// list positions of the wrong length were used as they were (reads and writes past the
// end), and a next_stage of the wrong type was "run failed" (exit 1).
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <grainlab/component.hpp>
#include <grainlab/errors.hpp>
#include <grainlab/state.hpp>

#include "checkpoint.hpp"

using grainlab::json;

namespace {
// A real mid-stage checkpoint of a 300-grain scene in a cuboid (tests/fuzz/seeds).
json seed() {
  std::ifstream in(GRAINLAB_SOURCE_DIR "/tests/fuzz/seeds/checkpoint/mid_stage_contacts.cbor", std::ios::binary);
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), {});
  return grainlab::detail::parse_checkpoint(bytes, "seed.cbor");
}

// "" when the checkpoint passes, else the InputError's message.
std::string problem(const json& j) {
  grainlab::SimState s;
  s.materials.names = {"sand"};
  s.walls.list.resize(6);
  try {
    grainlab::detail::restore_state(j, s);
    grainlab::detail::check_resume_fields(j, 2, s.particles.size(), s.walls.list.size(), grainlab::kPhases);
  } catch (const grainlab::InputError& e) {
    return e.what();
  }
  return "";
}
#define EXPECT_HAS(text, part) EXPECT_NE(std::string(text).find(part), std::string::npos) << (text)
}  // namespace

TEST(CheckpointChecks, ARealCheckpointPasses) {
  const json j = seed();
  ASSERT_FALSE(j.at("history").at("pw").at("keys").empty());  // the seed has wall contacts
  EXPECT_EQ(problem(j), "");
}

TEST(CheckpointChecks, EachDamageIsNamed) {
  json j = seed();
  j["next_stage"] = "one";
  EXPECT_HAS(problem(j), "checkpoint: next_stage is not a whole number >= 0; the file is damaged");
  j = seed();
  j["next_stage"] = 7;
  EXPECT_HAS(problem(j), "checkpoint: next_stage = 7 is past the experiment's 2 stages");
  j = seed();
  j["history"]["pw"]["keys"][0] = (std::uint64_t(1) << 32) | 99;  // wall 99 of 6
  EXPECT_HAS(problem(j), "checkpoint: history/pw/keys names wall 99 of 6");
  j = seed();
  j["history"]["pp"]["history"][0].push_back(1.0);
  EXPECT_HAS(problem(j), "checkpoint: history/pp/history/0 does not hold one value per contact");
  j = seed();
  j["schedule"].begin().value()["phase_last"] = json::array({0.0});
  EXPECT_HAS(problem(j), "phase_last does not hold 6 values");
  j = seed();
  j["history"]["build"]["y0"] = json::array({0.0});
  EXPECT_HAS(problem(j), "checkpoint: history/build/y0 does not hold one value per particle");
  j = seed();
  j.erase("components");
  EXPECT_HAS(problem(j), "checkpoint: components is missing");
  // Found with fuzz_checkpoint's sanitizers: a float where an integer is read was cast
  // (undefined behaviour for 1e30), a field of 2^61 components was allocated (length_error).
  j = seed();
  j["particles"]["material"][0] = 1e10;
  EXPECT_HAS(problem(j), "checkpoint: particles/material[0] = 10000000000.0 is not a whole number in [0, 65535]");
  j = seed();
  j["particles"]["id"][0] = 1e30;
  EXPECT_HAS(problem(j), "checkpoint: particles/id[0] = 1e+30 is not a whole number");
  j = seed();
  j["step"] = 1e300;
  EXPECT_HAS(problem(j), "checkpoint: step = 1e+300 is not a whole number");
  j = seed();
  j["particles"]["fields"] = json::array({{{"name", "f"}, {"components", std::uint64_t(1) << 61}, {"data", json::binary({})}}});
  EXPECT_HAS(problem(j), "checkpoint: particles/fields/f/components = 2305843009213693952 is not a whole number in [1, 64]");
  j = seed();
  j["mid_stage"] = true;
  j["stage_t0"] = "later";
  EXPECT_HAS(problem(j), "checkpoint: stage_t0 is not a finite number");
}

// Found by fuzz_checkpoint (ASan: stack-overflow): nlohmann's CBOR reader recursed once per
// nested array, so a small file nested all the way down overflowed the stack.
TEST(CheckpointChecks, DeeplyNestedCborIsRefused) {
  std::vector<std::uint8_t> bytes(100000, 0x81);  // an array of one array of one array ...
  bytes.push_back(0xF6);                          // ... of null
  try {
    grainlab::detail::parse_checkpoint(bytes, "deep.cbor");
    FAIL();
  } catch (const grainlab::InputError& e) {
    EXPECT_HAS(e.what(), "deep.cbor: not a grainlab checkpoint (nested more than 512 levels deep)");
  }
  EXPECT_EQ(problem(seed()), "");  // a real checkpoint still reads
}
