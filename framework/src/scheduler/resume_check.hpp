#pragma once
// What a resume checks before it uses a checkpoint: the experiment given now defines the
// same physics (fingerprint.hpp), and the results folder holds this run's file, not another's.
#include <string>
#include <vector>

#include "grainlab/params.hpp"

namespace grainlab::detail {

// The fingerprint a checkpoint taken before stage `next_stage` (or inside it) carries.
json checkpoint_fingerprint(const json& doc, std::size_t next_stage, bool mid_stage);

// Throws InputError naming every difference in physics between the checkpoint's experiment
// and `doc` that neither `allow_all` nor a pointer of `allowed` accepts, with the flags that
// would accept them. Returns the accepted differences (printed as warnings by the caller).
std::vector<std::string> check_same_physics(const json& checkpoint, const std::string& path, const json& doc,
                                            const std::vector<std::string>& allowed, bool allow_all);

// Throws InputError when <out_dir>/results.h5 was written by another run than the one the
// checkpoint continues (its run id, or for files and checkpoints older than run ids its
// experiment name): resuming would merge the two runs' rows.
void check_results_belong(const json& checkpoint, const std::string& path, const std::string& out_dir);

}  // namespace grainlab::detail
