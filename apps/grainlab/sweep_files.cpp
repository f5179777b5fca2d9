// Reading and writing the sweep output folder: manifest, variant documents, statuses.
#include "sweep_files.hpp"

#include <grainlab/utc_time.hpp>

#include <unistd.h>

#include <ctime>
#include <fstream>
#include <sstream>

#include <grainlab/errors.hpp>
#include <grainlab/experiment.hpp>

namespace grainlab::cli {

void write_json_atomic(const fs::path& path, const json& value) {
  const fs::path tmp = path.string() + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary);
    out << value.dump(2) << "\n";
    if (!out) throw RunError(tmp.string() + ": cannot write the file");
  }
  fs::rename(tmp, path);
}

json read_json_or_null(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return nullptr;
  std::ostringstream ss;
  ss << in.rdbuf();
  try {
    return json::parse(ss.str());
  } catch (const json::exception&) {
    return nullptr;
  }
}

std::string utc_now() { return utc_time_text(); }

namespace {

// Where a variant's axes change its document (a pointer, a component, one of its params):
// a variant resuming from the shared stages' checkpoint passes them as --allow-changed,
// since these changes are the point of the sweep, and any other change of physics is still
// refused (docs/sweeps.md).
json changed_pointers(const Sweep& sw, const json& doc) {
  json out = json::array();
  for (const auto& ax : sw.axes) {
    if (!ax.pointer.empty()) {
      out.push_back(ax.pointer);
      continue;
    }
    const json& cs = doc.at("components");
    for (std::size_t k = 0; k < cs.size(); ++k)
      if (cs[k].value("id", "") == ax.component)
        out.push_back("/components/" + std::to_string(k) + (ax.param.empty() ? "" : "/params/" + ax.param));
  }
  return out;
}

}  // namespace

json write_sweep_folder(const fs::path& dir, const Sweep& sw, const std::string& base_file) {
  fs::create_directories(dir);
  const json old = read_json_or_null(dir / "sweep.json");
  json m = {{"name", sw.name},
            {"base_file", fs::absolute(base_file).string()},
            {"created", old.is_object() && old.contains("created") ? old["created"] : json(utc_now())},
            {"combine", sw.combine},
            {"reference", sw.reference_label.empty() ? json(nullptr) : json(sw.reference_label)},
            {"variants", json::array()},
            {"slurm_jobs", old.is_object() && old.contains("slurm_jobs") ? old["slurm_jobs"] : json::array()}};
  for (const auto& v : sw.variants) {
    json changes = json::object();
    for (auto& [axis, label] : v.changes) changes[axis] = label;
    m["variants"].push_back({{"index", v.index}, {"label", v.label}, {"folder", v.folder},
                             {"changes", changes}, {"doc_hash", v.doc_hash},
                             {"allow_changed", changed_pointers(sw, v.doc)}});
    const fs::path f = dir / v.folder;
    fs::create_directories(f);
    write_json_atomic(f / "experiment.json", v.doc);
    write_json_atomic(f / "variant.json", {{"sweep", sw.name}, {"index", v.index}, {"label", v.label}, {"changes", changes}});
  }
  if (sw.shared_stages > 0) {
    // The shared run's checkpoint at the end of its last stage: what every variant resumes.
    const std::size_t last = sw.shared_stages - 1;
    const std::string stage = sw.shared_doc["stages"][last].at("name").get<std::string>();
    m["shared"] = {{"index", -1}, {"label", "shared stages"}, {"folder", "shared"}, {"doc_hash", sw.shared_hash},
                   {"stages", sw.shared_stages},
                   {"checkpoint", "shared/checkpoint_" + std::to_string(last) + "_" + stage + ".cbor"}};
    fs::create_directories(dir / "shared");
    write_json_atomic(dir / "shared" / "experiment.json", sw.shared_doc);
  }
  write_json_atomic(dir / "sweep.json", m);
  return m;
}

json read_manifest(const fs::path& dir) {
  json m = read_json_or_null(dir / "sweep.json");
  if (!m.is_object() || !m.contains("variants"))
    throw InputError((dir / "sweep.json").string() + ": not a sweep output folder (no readable sweep.json)");
  return m;
}

bool variant_done(const fs::path& dir, const json& entry) {
  const json st = read_json_or_null(dir / entry.at("folder").get<std::string>() / "status.json");
  return st.is_object() && st.value("exit_code", -1) == 0 && st.value("doc_hash", "") == entry.at("doc_hash");
}

void clear_outputs(const fs::path& folder) {
  if (!fs::exists(folder)) return;
  for (const auto& e : fs::directory_iterator(folder)) {
    const std::string n = e.path().filename().string();
    if (n != "experiment.json" && n != "variant.json") fs::remove_all(e.path());
  }
}

}  // namespace grainlab::cli
