// A sweep document checked as a whole: the base (with its sweep block, which the schema
// describes), the expansion, then every variant through the normal validation. A variant's
// problem inside a changed place is reported at the axis value that put it there.
#include <algorithm>

#include "grainlab/errors.hpp"
#include "grainlab/experiment.hpp"
#include "grainlab/sweep.hpp"

namespace grainlab {
namespace {

bool under(const std::string& ptr, const std::string& base) {
  return ptr == base || ptr.rfind(base + "/", 0) == 0;
}

// The place in the sweep block a variant's problem at `ptr` comes from, or "".
std::string sweep_place(const json& doc, const Sweep& sw, const SweepVariant& var, const std::string& ptr) {
  for (std::size_t k = 0; k < sw.axes.size(); ++k) {
    const auto& ax = sw.axes[k];
    const std::string vp = "/sweep/axes/" + std::to_string(k) + "/values/" + std::to_string(var.value_index[k]);
    if (!ax.pointer.empty()) {
      if (under(ptr, ax.pointer)) return vp + ptr.substr(ax.pointer.size());
      continue;
    }
    const json& cs = doc.at("components");
    for (std::size_t i = 0; i < cs.size(); ++i) {
      if (!cs[i].is_object() || cs[i].value("id", "") != ax.component) continue;
      const std::string cp = "/components/" + std::to_string(i);
      if (!ax.param.empty()) {
        const std::string pp = cp + "/params/" + ax.param;
        if (under(ptr, pp)) return vp + ptr.substr(pp.size());
        continue;
      }
      for (const char* key : {"plugin", "params", "uses", "every"}) {
        const std::string kp = cp + "/" + key;
        const bool from_value = std::string(key) == "plugin" || std::string(key) == "params" ||
                                ax.values[var.value_index[k]].contains(key);
        if (from_value && under(ptr, kp)) return vp + ptr.substr(cp.size());
      }
    }
  }
  return "";
}

void push_unique(std::vector<std::string>& out, std::string m) {
  if (std::find(out.begin(), out.end(), m) == out.end()) out.push_back(std::move(m));
}

std::string pointer_of(const std::string& m) { return m.substr(0, m.find(": ")); }

// The schema's messages, then the expansion's: the expansion's explain a schema wrapper
// ("does not match the layout", e.g. an axis with both pointer and component) and replace
// it; at a pointer the schema already explained, the schema's message stays alone.
std::vector<std::string> merge(const std::vector<std::string>& schema, const std::vector<std::string>& expansion) {
  std::vector<std::string> out;
  for (auto& m : schema) {
    bool explained = false;
    if (m.find("does not match the layout") != std::string::npos)
      for (auto& e : expansion) explained = explained || under(pointer_of(e), pointer_of(m));
    if (!explained) out.push_back(m);
  }
  for (auto& e : expansion) {
    bool said = false;
    for (auto& m : out) said = said || pointer_of(m) == pointer_of(e);
    if (!said) push_unique(out, e);
  }
  return out;
}

}  // namespace

Sweep resolve_sweep(const std::string& path, const std::vector<std::string>& overrides, const Registry& reg) {
  std::vector<std::string> errors;
  json doc = load_with_overrides(path, overrides, errors);
  auto fail = [&](std::vector<std::string> msgs) {
    for (auto& e : msgs) e = path + ": " + e;
    throw InputError(msgs);
  };
  if (!errors.empty()) fail(errors);
  if (!doc.is_object() || !doc.contains("sweep"))
    fail({"/sweep: no sweep block; run the document with `grainlab run`"});
  json base = doc;
  errors = validate_experiment(base, reg);  // the schema checks the sweep block's shape too
  Sweep sw;
  std::vector<std::string> expansion;
  try {
    sw = expand_sweep(doc);
  } catch (const InputError& e) {
    expansion = e.messages;
  }
  if (!errors.empty() || !expansion.empty()) fail(merge(errors, expansion));
  for (const auto& var : sw.variants) {
    json v = var.doc;
    for (auto& m : validate_experiment(v, reg)) {
      const std::string ptr = m.substr(0, m.find(": "));
      const std::string place = sweep_place(doc, sw, var, ptr);
      if (!place.empty()) push_unique(errors, path + ": " + place + m.substr(ptr.size()));
      else push_unique(errors, path + " [variant " + var.label + "]: " + m);
    }
  }
  if (!errors.empty()) throw InputError(errors);
  return sw;
}

}  // namespace grainlab
