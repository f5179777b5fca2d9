// The sweep block's expansion (docs/sweeps.md): axes -> labels -> combinations (grid or
// zip) -> one document per combination. Structural problems are InputError messages that
// start with the pointer of the offending place in the sweep block.
#include <algorithm>
#include <charconv>
#include <cstdio>
#include <set>

#include "grainlab/errors.hpp"
#include "grainlab/experiment.hpp"
#include "grainlab/sweep.hpp"
#include "grainlab/number_text.hpp"

namespace grainlab {
namespace {

// Shortest round-trip text: what is printed reads back as the value.
std::string number_text(const json& v) {
  return v.is_number_integer() ? v.dump() : grainlab::number_text(v.get<double>());
}

std::string value_label(const json& v, bool swap) {
  if (swap && v.is_object() && v.contains("plugin") && v["plugin"].is_string()) {
    std::string p = v["plugin"];
    auto slash = p.find('/');
    return slash == std::string::npos ? p : p.substr(slash + 1);
  }
  if (v.is_number()) return number_text(v);
  if (v.is_string()) return v.get<std::string>();
  if (v.is_array()) {
    std::string s;
    for (std::size_t i = 0; i < v.size(); ++i) s += (i ? "x" : "") + value_label(v[i], false);
    return s;
  }
  return v.dump();  // booleans, null, objects
}

std::string at(std::size_t a) { return "/sweep/axes/" + std::to_string(a); }

struct Parser {
  const json& doc;
  std::vector<std::string> errors = {};

  void add(std::string ptr, std::string msg) { errors.push_back(ptr + ": " + msg); }

  std::size_t component_index(const std::string& id) const {
    const json& cs = doc.at("components");
    for (std::size_t i = 0; i < cs.size(); ++i)
      if (cs[i].is_object() && cs[i].value("id", "") == id) return i;
    return cs.size();
  }

  SweepAxis axis(const json& a, std::size_t k) {
    SweepAxis ax;
    const std::string p = at(k);
    if (!a.is_object()) {
      add(p, "expected an object with name, values and pointer or component");
      return ax;
    }
    static const std::set<std::string> known = {"name", "pointer", "component", "param", "values", "labels"};
    for (auto it = a.begin(); it != a.end(); ++it)
      if (!known.count(it.key())) add(p + "/" + it.key(), "unknown key; an axis has name, pointer or component (+ param), values, labels");
    if (!a.contains("name") || !a["name"].is_string() || a["name"].get<std::string>().empty())
      add(p + "/name", "expected a non-empty string naming the axis");
    else
      ax.name = a["name"];
    const bool has_ptr = a.contains("pointer"), has_comp = a.contains("component");
    if (has_ptr == has_comp)
      add(p, "give exactly one of pointer (a JSON pointer into the document) or component (a component id)");
    if (has_ptr) {
      if (!a["pointer"].is_string() || a["pointer"].get<std::string>().rfind("/", 0) != 0)
        add(p + "/pointer", "expected a JSON pointer starting with '/'");
      else if (a["pointer"].get<std::string>().rfind("/sweep", 0) == 0)
        add(p + "/pointer", "an axis cannot change the sweep block itself");
      else
        ax.pointer = a["pointer"];
      if (a.contains("param")) add(p + "/param", "param goes with component, not pointer");
    }
    if (has_comp) {
      if (!a["component"].is_string()) add(p + "/component", "expected a component id");
      else if (component_index(a["component"]) == doc.at("components").size())
        add(p + "/component", "no component has id '" + a["component"].get<std::string>() + "'");
      else
        ax.component = a["component"];
      if (a.contains("param")) {
        if (!a["param"].is_string() || a["param"].get<std::string>().empty())
          add(p + "/param", "expected a parameter name");
        else
          ax.param = a["param"];
      }
    }
    if (!a.contains("values") || !a["values"].is_array() || a["values"].empty()) {
      add(p + "/values", "expected a non-empty array of values");
      return ax;
    }
    ax.values = a["values"].get<std::vector<json>>();
    const bool swap = has_comp && !a.contains("param");
    if (swap)
      for (std::size_t j = 0; j < ax.values.size(); ++j) swap_value(ax.values[j], p + "/values/" + std::to_string(j));
    labels(a, ax, swap, p);
    return ax;
  }

  // A component swap's value: plugin (required), params, and other component keys.
  void swap_value(const json& v, const std::string& p) {
    if (!v.is_object() || !v.contains("plugin") || !v["plugin"].is_string()) {
      add(p, "a component swap takes an object with plugin (and optional params, uses, every)");
      return;
    }
    for (auto it = v.begin(); it != v.end(); ++it)
      if (it.key() == "id") add(p + "/id", "a swap keeps the component's id; remove it");
      else if (it.key() != "plugin" && it.key() != "params" && it.key() != "uses" && it.key() != "every")
        add(p + "/" + it.key(), "unknown key; a swap value has plugin, params, uses, every");
  }

  void labels(const json& a, SweepAxis& ax, bool swap, const std::string& p) {
    if (a.contains("labels")) {
      const json& l = a["labels"];
      bool ok = l.is_array() && l.size() == ax.values.size();
      for (std::size_t i = 0; ok && i < l.size(); ++i) ok = l[i].is_string() && !l[i].get<std::string>().empty();
      if (!ok) {
        add(p + "/labels", "expected " + std::to_string(ax.values.size()) + " non-empty strings, one per value");
        return;
      }
      ax.labels = l.get<std::vector<std::string>>();
    } else {
      for (auto& v : ax.values) ax.labels.push_back(value_label(v, swap));
    }
    std::set<std::string> seen;
    for (std::size_t i = 0; i < ax.labels.size(); ++i)
      if (!seen.insert(ax.labels[i]).second)
        add(p + (a.contains("labels") ? "/labels/" + std::to_string(i) : "/values/" + std::to_string(i)),
            "label '" + ax.labels[i] + "' appears twice on this axis; labels must be unique" +
                (a.contains("labels") ? "" : " (give labels)"));
  }
};

// Applies one axis value to a variant document; problems name the axis value.
void apply(json& v, const SweepAxis& ax, std::size_t j, const std::string& vp, std::vector<std::string>& errors) {
  const json& value = ax.values[j];
  if (!ax.pointer.empty()) {
    try {
      apply_override(v, ax.pointer + "=" + value.dump());
    } catch (const InputError& e) {
      for (auto& m : e.messages) {
        auto colon = m.find(": ", m.find('='));  // after "--set /p=value"
        errors.push_back(vp + ": " + (colon == std::string::npos ? m : m.substr(colon + 2)));
      }
    }
    return;
  }
  for (auto& c : v["components"]) {
    if (!c.is_object() || c.value("id", "") != ax.component) continue;
    if (!ax.param.empty()) {
      if (!c.contains("params") || !c["params"].is_object()) c["params"] = json::object();
      c["params"][ax.param] = value;
    } else {  // a swap replaces plugin and params; uses/every only when given
      c["plugin"] = value["plugin"];
      c["params"] = value.value("params", json::object());
      for (const char* k : {"uses", "every"})
        if (value.contains(k)) c[k] = value[k];
    }
  }
}

}  // namespace

std::string sanitize_label(const std::string& label) {
  std::string s;
  for (char c : label) {
    bool ok = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '.' || c == '_' ||
              c == '=' || c == '-';
    s += ok ? c : '-';
  }
  return s;
}

std::string sweep_doc_hash(const json& doc) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : doc.dump()) h = (h ^ c) * 1099511628211ull;
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

Sweep expand_sweep(const json& doc) {
  if (!doc.is_object() || !doc.contains("sweep")) throw InputError("/sweep: the document has no sweep block");
  if (!doc.contains("components") || !doc["components"].is_array())
    throw InputError("/components: a sweep needs the document's components array");
  const json& sw = doc["sweep"];
  if (!sw.is_object()) throw InputError("/sweep: expected an object with axes");
  Parser ps{doc};
  Sweep out;
  out.name = sw.value("name", doc.value("experiment", std::string("sweep")));
  out.combine = sw.value("combine", std::string("grid"));
  if (out.combine != "grid" && out.combine != "zip") ps.add("/sweep/combine", "expected \"grid\" or \"zip\"");
  for (const char* k : {"jobs", "threads", "slurm"})
    if (sw.contains(k)) out.options[k] = sw[k];
  if (sw.contains("shared_stages")) {
    const json& n = sw["shared_stages"];
    const std::size_t stages = doc.contains("stages") && doc["stages"].is_array() ? doc["stages"].size() : 0;
    if (!n.is_number_integer() || n.get<long>() < 0 || std::size_t(n.get<long>()) >= stages)
      ps.add("/sweep/shared_stages", "expected a whole number from 0 to " + std::to_string(stages ? stages - 1 : 0) +
                                         " (the stages before the first one the variants run themselves)");
    else
      out.shared_stages = n.get<std::size_t>();
  }
  if (!sw.contains("axes") || !sw["axes"].is_array() || sw["axes"].empty())
    throw InputError("/sweep/axes: expected a non-empty array of axes");
  std::set<std::string> names;
  for (std::size_t k = 0; k < sw["axes"].size(); ++k) {
    out.axes.push_back(ps.axis(sw["axes"][k], k));
    if (!out.axes.back().name.empty() && !names.insert(out.axes.back().name).second)
      ps.add(at(k) + "/name", "axis name '" + out.axes.back().name + "' appears twice");
  }
  if (!ps.errors.empty()) throw InputError(ps.errors);

  // Combinations: grid = cartesian product (last axis fastest), zip = the i-th of each.
  std::vector<std::vector<std::size_t>> combos;
  if (out.combine == "zip") {
    for (std::size_t k = 1; k < out.axes.size(); ++k)
      if (out.axes[k].values.size() != out.axes[0].values.size())
        ps.add(at(k) + "/values", "zip needs axes of equal length: " + std::to_string(out.axes[k].values.size()) +
                                      " values here, " + std::to_string(out.axes[0].values.size()) + " on axis 0");
    if (!ps.errors.empty()) throw InputError(ps.errors);
    for (std::size_t i = 0; i < out.axes[0].values.size(); ++i) combos.push_back(std::vector<std::size_t>(out.axes.size(), i));
  } else {
    combos.push_back({});
    for (auto& ax : out.axes) {
      std::vector<std::vector<std::size_t>> next;
      for (auto& c : combos)
        for (std::size_t j = 0; j < ax.values.size(); ++j) {
          next.push_back(c);
          next.back().push_back(j);
        }
      combos = std::move(next);
    }
  }

  json base = doc;
  base.erase("sweep");
  const std::string experiment = doc.value("experiment", std::string("sweep"));
  if (out.shared_stages > 0) {
    out.shared_doc = base;
    auto& st = out.shared_doc["stages"];
    st.erase(st.begin() + std::ptrdiff_t(out.shared_stages), st.end());
    out.shared_doc["experiment"] = experiment + "[shared stages]";
    out.shared_hash = sweep_doc_hash(out.shared_doc);
  }
  for (std::size_t i = 0; i < combos.size(); ++i) {
    SweepVariant var;
    var.index = i;
    var.value_index = combos[i];
    var.doc = base;
    for (std::size_t k = 0; k < out.axes.size(); ++k) {
      const auto& ax = out.axes[k];
      const std::size_t j = combos[i][k];
      var.changes.emplace_back(ax.name, ax.labels[j]);
      var.label += (k ? "," : "") + ax.name + "=" + ax.labels[j];
      apply(var.doc, ax, j, at(k) + "/values/" + std::to_string(j), ps.errors);
    }
    var.doc["experiment"] = experiment + "[" + var.label + "]";
    char num[24];
    std::snprintf(num, sizeof num, "%03zu_", i);
    var.folder = num + sanitize_label(var.label);
    var.doc_hash = sweep_doc_hash(var.doc);
    out.variants.push_back(std::move(var));
  }
  // The same bad value fails in every variant that uses it: report it once.
  std::vector<std::string> unique;
  for (auto& e : ps.errors)
    if (std::find(unique.begin(), unique.end(), e) == unique.end()) unique.push_back(e);
  if (!unique.empty()) throw InputError(unique);

  if (sw.contains("reference")) {
    const json& r = sw["reference"];
    std::vector<std::string> msgs;
    if (!r.is_object()) throw InputError("/sweep/reference: expected an object axis name -> value label");
    for (auto it = r.begin(); it != r.end(); ++it)
      if (!names.count(it.key())) msgs.push_back("/sweep/reference/" + it.key() + ": no axis has this name");
    for (auto& ax : out.axes)
      if (!r.contains(ax.name)) msgs.push_back("/sweep/reference: axis '" + ax.name + "' has no label here");
    if (!msgs.empty()) throw InputError(msgs);
    for (auto& var : out.variants) {
      bool match = true;
      for (auto& [axis, label] : var.changes) match = match && r[axis].is_string() && r[axis].get<std::string>() == label;
      if (match) out.reference_label = var.label;
    }
    if (out.reference_label.empty())
      throw InputError("/sweep/reference: no variant has these labels (" + r.dump() + ")");
  }
  return out;
}

}  // namespace grainlab
