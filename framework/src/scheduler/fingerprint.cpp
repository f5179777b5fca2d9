#include "fingerprint.hpp"

#include <algorithm>
#include <map>
#include <set>

#include "grainlab/number_text.hpp"

namespace grainlab::detail {
namespace {

const char* const kEndKeys[] = {"until", "max_steps", "on_max_steps"};

std::string escape(const std::string& key) {  // RFC 6901
  std::string s;
  for (char c : key) s += c == '~' ? "~0" : c == '/' ? "~1" : std::string(1, c);
  return s;
}

std::string text(const json& v) {
  if (v.is_null()) return "absent";
  if (v.is_number_float()) return number_text(v.get<double>());
  if (v.is_string()) return v.get<std::string>();
  return v.dump();
}

// A missing object compares as an empty one, so a change is named at its leaf
// (/components/2/params/rtol, not /components/2/params): what --allow-changed names.
void diff(const json& a, const json& b, const std::string& at, std::vector<Change>& out) {
  const bool ao = a.is_object() || (a.is_null() && b.is_object());
  const bool bo = b.is_object() || (b.is_null() && a.is_object());
  if (ao && bo) {
    const json ea = a.is_null() ? json::object() : a, eb = b.is_null() ? json::object() : b;
    std::set<std::string> keys;
    for (auto it = ea.begin(); it != ea.end(); ++it) keys.insert(it.key());
    for (auto it = eb.begin(); it != eb.end(); ++it) keys.insert(it.key());
    for (const auto& k : keys)
      diff(ea.contains(k) ? ea[k] : json(), eb.contains(k) ? eb[k] : json(), at + "/" + escape(k), out);
    return;
  }
  if (a.is_array() && b.is_array() && a.size() == b.size()) {
    for (std::size_t i = 0; i < a.size(); ++i) diff(a[i], b[i], at + "/" + std::to_string(i), out);
    return;
  }
  if (a != b) out.push_back({at.empty() ? "/" : at, text(a), text(b)});
}

std::string joined(const json& ids) {
  std::string s;
  for (const auto& id : ids) s += (s.empty() ? "" : ", ") + id.get<std::string>();
  return s;
}

}  // namespace

json physics_fingerprint(const json& doc, std::size_t next_stage, bool mid_stage,
                         const std::function<bool(const std::string&)>& is_sink) {
  json fp = json::object();
  for (const char* k : {"materials", "dem", "walls", "gravity"})
    fp[k] = doc.contains(k) ? doc.at(k) : json();
  std::map<std::string, json> by_id;
  for (const auto& c : doc.at("components")) by_id[c.at("id").get<std::string>()] = c;
  auto sink = [&](const std::string& id) {
    return by_id.count(id) && is_sink(by_id.at(id).at("plugin").get<std::string>());
  };

  // The stages so far, without their sinks; the components they used (and those these use).
  const json& stages = doc.at("stages");
  const std::size_t last = std::min(stages.size(), next_stage + (mid_stage ? 1 : 0));
  json st = json::array();
  std::set<std::string> used;
  for (std::size_t k = 0; k < last; ++k) {
    json s = stages[k];
    if (k == next_stage)
      for (const char* e : kEndKeys) s.erase(e);
    json ids = json::array();
    for (const auto& id : s.value("components", json::array()))
      if (!sink(id.get<std::string>())) {
        ids.push_back(id);
        used.insert(id.get<std::string>());
      }
    s["components"] = ids;
    st.push_back(s);
  }
  for (std::vector<std::string> todo(used.begin(), used.end()); !todo.empty();) {
    const std::string id = todo.back();
    todo.pop_back();
    if (!by_id.count(id)) continue;
    const json uses = by_id.at(id).value("uses", json::object());  // held: items() refers to it
    for (const auto& [role, target] : uses.items())
      if (target.is_string() && !sink(target.get<std::string>()) && used.insert(target.get<std::string>()).second)
        todo.push_back(target.get<std::string>());
  }
  fp["stages"] = st;
  // Components by id (an added sink or later-stage component shifts no index here), and
  // their order, in which the contact models compose.
  json comps = json::object(), order = json::array();
  for (const auto& c : doc.at("components")) {
    const std::string id = c.at("id").get<std::string>();
    if (!used.count(id)) continue;
    comps[id] = c;
    order.push_back(id);
  }
  fp["components"] = comps;
  fp["component_order"] = order;
  return fp;
}

std::vector<Change> fingerprint_changes(const json& then, const json& now, const json& now_doc) {
  std::vector<Change> out;
  for (const char* k : {"materials", "dem", "walls", "gravity", "stages"})
    diff(then.value(k, json()), now.value(k, json()), std::string("/") + k, out);
  std::map<std::string, std::size_t> index;
  const json& cs = now_doc.at("components");
  for (std::size_t i = 0; i < cs.size(); ++i) index[cs[i].at("id").get<std::string>()] = i;
  const json tc = then.value("components", json::object()), nc = now.value("components", json::object());
  std::set<std::string> ids;
  for (auto it = tc.begin(); it != tc.end(); ++it) ids.insert(it.key());
  for (auto it = nc.begin(); it != nc.end(); ++it) ids.insert(it.key());
  for (const auto& id : ids) {
    const std::string at = index.count(id) ? "/components/" + std::to_string(index.at(id))
                                           : "/components (id '" + id + "')";
    if (!tc.contains(id) || !nc.contains(id)) {
      out.push_back({at, tc.contains(id) ? "component '" + id + "' (" + tc[id].value("plugin", "") + ")" : "absent",
                     nc.contains(id) ? "component '" + id + "' (" + nc[id].value("plugin", "") + ")" : "absent"});
      continue;
    }
    diff(tc[id], nc[id], at, out);
  }
  // The order of the components both have (contact models compose in graph order).
  json to = json::array(), no = json::array();
  for (const auto& id : then.value("component_order", json::array()))
    if (nc.contains(id.get<std::string>())) to.push_back(id);
  for (const auto& id : now.value("component_order", json::array()))
    if (tc.contains(id.get<std::string>())) no.push_back(id);
  if (to != no) out.push_back({"/components", "in the order " + joined(to), "in the order " + joined(no)});
  return out;
}

bool change_allowed(const std::string& pointer, const std::vector<std::string>& allowed) {
  for (const auto& a : allowed) {
    const std::string p = a.size() > 1 && a.back() == '/' ? a.substr(0, a.size() - 1) : a;
    if (pointer == p || p == "/" || pointer.rfind(p + "/", 0) == 0) return true;
  }
  return false;
}

}  // namespace grainlab::detail
