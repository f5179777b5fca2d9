#include "resume_check.hpp"

#include <filesystem>

#include "fingerprint.hpp"
#include "grainlab/errors.hpp"
#include "grainlab/hdf5_recorder.hpp"

namespace grainlab::detail {

json checkpoint_fingerprint(const json& doc, std::size_t next_stage, bool mid_stage) {
  // A plugin's category is the part of its name before '/' (plugin.hpp): no registry needed,
  // so a checkpoint names its sinks even when their library is gone.
  return physics_fingerprint(doc, next_stage, mid_stage,
                             [](const std::string& plugin) { return plugin.rfind("sink/", 0) == 0; });
}

std::vector<std::string> check_same_physics(const json& ck, const std::string& path, const json& doc,
                                            const std::vector<std::string>& allowed, bool allow_all) {
  const std::size_t next = ck.at("next_stage").get<std::size_t>();
  const bool mid = ck.value("mid_stage", false);
  json then;
  if (ck.contains("fingerprint")) then = ck.at("fingerprint");
  // Checkpoints written before the fingerprint carry the whole resolved experiment: the
  // same fingerprint is taken from it, so they are checked alike.
  else if (ck.contains("config") && ck.at("config").is_object()) then = checkpoint_fingerprint(ck.at("config"), next, mid);
  else if (allow_all) return {path + ": holds no experiment to compare with; resumed unchecked (--allow-changes)"};
  else
    throw InputError(path + ": the checkpoint holds no record of its experiment, so a changed physics could not be "
                            "told; pass --allow-changes to resume it unchecked");
  std::vector<std::string> refused, accepted, pointers;
  for (const Change& c : fingerprint_changes(then, checkpoint_fingerprint(doc, next, mid), doc)) {
    const std::string line = c.pointer + ": " + c.then + " in the checkpoint, " + c.now + " now";
    if (allow_all || change_allowed(c.pointer, allowed)) {
      accepted.push_back(line);
      continue;
    }
    refused.push_back(line);
    pointers.push_back(c.pointer);
  }
  if (refused.empty()) return accepted;
  std::vector<std::string> msg = {path + ": the experiment differs from the one this checkpoint continues, in what "
                                         "defines its physics (the stages up to the checkpoint's and what they use):"};
  constexpr std::size_t kListed = 20;
  for (std::size_t k = 0; k < refused.size() && k < kListed; ++k) msg.push_back(refused[k]);
  if (refused.size() > kListed) msg.push_back("... and " + std::to_string(refused.size() - kListed) + " more");
  // A component whose plugin changed is named whole (its params change with it).
  std::vector<std::string> named;
  for (const auto& p : pointers) {
    const auto cut = p.rfind("/plugin");
    if (p.rfind("/components/", 0) == 0 && cut != std::string::npos && cut + 7 == p.size())
      named.push_back(p.substr(0, cut));
  }
  for (const auto& p : pointers)
    if (!change_allowed(p, named)) named.push_back(p);
  std::string flags;
  for (std::size_t k = 0; k < named.size() && k < kListed; ++k) flags += " --allow-changed " + named[k];
  msg.push_back("resume with the checkpoint's experiment, or pass" + flags +
                " (or --allow-changes) to accept a deliberate change");
  throw InputError(msg);
}

void check_results_belong(const json& ck, const std::string& path, const std::string& out_dir) {
  const std::string file = (std::filesystem::path(out_dir) / "results.h5").string();
  if (!std::filesystem::exists(file)) return;
  const ResultsIdentity have = read_results_identity(file);
  const std::string want_id = ck.value("results_run_id", "");
  const std::string want_exp = ck.contains("config") ? ck.at("config").value("experiment", "") : "";
  // The run id when both carry one; older files or checkpoints: the experiment's name.
  const bool same = !want_id.empty() && !have.run_id.empty() ? want_id == have.run_id
                                                             : want_exp == have.experiment;
  if (same) return;
  auto who = [](const std::string& id, const std::string& exp) {
    return "experiment '" + exp + "'" + (id.empty() ? "" : ", run " + id);
  };
  throw InputError(file + ": holds the results of another run (" + who(have.run_id, have.experiment) +
                   ") than the one " + path + " continues (" + who(want_id, want_exp) +
                   "); resuming would merge the two. Resume into the folder of the run that wrote the "
                   "checkpoint, or into a new --out (its results.h5 then starts at the checkpoint)");
}

}  // namespace grainlab::detail
