// Fuzz target: any bytes as the checkpoint given to `grainlab run --resume`, through the
// checks resume makes before using it (parse_checkpoint, restore_state, check_resume_fields)
// for a scene like the seeds' (two materials, a cuboid's six walls, three stages). A damaged
// file must end in grainlab's InputError; any other exception, a crash, a leak or UB is a
// finding.
#include <cstddef>
#include <cstdint>
#include <vector>

#include <grainlab/component.hpp>
#include <grainlab/errors.hpp>
#include <grainlab/state.hpp>

#include "checkpoint.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::vector<std::uint8_t> bytes(data, data + size);
  grainlab::SimState s;
  s.materials.names = {"sand", "wall"};
  s.walls.list.resize(6);
  try {
    const grainlab::json j = grainlab::detail::parse_checkpoint(bytes, "fuzz.ckpt");
    grainlab::detail::restore_state(j, s);
    grainlab::detail::check_resume_fields(j, 3, s.particles.size(), s.walls.list.size(), grainlab::kPhases);
  } catch (const grainlab::InputError&) {
    // refused as a damaged checkpoint: expected
  }
  return 0;
}
