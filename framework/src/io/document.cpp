// Reading documents (JSON or XML by extension), writing JSON text, and --set overrides.
#include <algorithm>
#include <fstream>
#include <set>
#include <sstream>
#include <vector>

#include "grainlab/errors.hpp"
#include "grainlab/experiment.hpp"

namespace grainlab {
namespace {

// The deepest [ / { nesting of a JSON text, strings skipped: checked before parsing.
std::size_t nesting_depth(const std::string& text) {
  std::size_t depth = 0, deepest = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\') ++i;
      else if (c == '"') in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      deepest = std::max(deepest, ++depth);
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
  return deepest;
}


std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open the file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// Line and column (1-based) of a byte offset, for parse errors.
std::string line_col(const std::string& text, std::size_t byte) {
  std::size_t line = 1, col = 1;
  for (std::size_t i = 0; i < byte && i < text.size(); ++i) {
    if (text[i] == '\n') { ++line; col = 1; } else { ++col; }
  }
  return std::to_string(line) + ":" + std::to_string(col);
}

// JSON as written, or an error naming the place: a key given twice in one object (the
// parser would keep the last silently) and nesting past kMaxDepth (a recursive descent
// deeper than that overflowed the stack at 1e5 levels).
constexpr std::size_t kMaxDepth = 256;
json parse_checked(const std::string& text, const std::string& path) {
  if (nesting_depth(text) >= kMaxDepth)  // before the parser recurses that deep
    throw InputError(path + ": invalid JSON: nested more than " + std::to_string(kMaxDepth) + " levels deep");
  std::vector<std::set<std::string>> keys;  // one per open object or array
  std::string problem;
  auto cb = [&](int, json::parse_event_t ev, json& parsed) {
    switch (ev) {
      case json::parse_event_t::object_start:
      case json::parse_event_t::array_start:
        keys.emplace_back();
        break;
      case json::parse_event_t::object_end:
      case json::parse_event_t::array_end:
        if (!keys.empty()) keys.pop_back();
        break;
      case json::parse_event_t::key:
        if (problem.empty() && !keys.empty() && !keys.back().insert(parsed.get<std::string>()).second)
          problem = "key '" + parsed.get<std::string>() + "' appears twice in one object";
        break;
      default:
        break;
    }
    return true;
  };
  json doc = json::parse(text, cb);
  if (!problem.empty()) throw InputError(path + ": invalid JSON: " + problem);
  return doc;
}

}  // namespace

json load_document(const std::string& path) {
  std::string text = read_file(path);
  if (ends_with(path, ".xml")) return xml_to_json(text, path);
  if (!ends_with(path, ".json"))
    throw InputError(path + ": unknown document type; expected a .json or .xml file");
  try {
    return parse_checked(text, path);
  } catch (const json::out_of_range& e) {  // a number past double's range: 1e400
    throw InputError(path + ": invalid JSON: " + std::string(e.what()).substr(std::string(e.what()).find(']') + 2) +
                     "; numbers must fit a double (|x| < 1.8e308)");
  } catch (const json::parse_error& e) {
    // nlohmann reports the byte after the offending token; point at the token itself.
    std::size_t at = e.byte > 0 ? e.byte - 1 : 0;
    std::string what = e.what();
    auto pos = what.find("syntax error");
    throw InputError(path + ":" + line_col(text, at) + ": invalid JSON: " +
                     (pos == std::string::npos ? what : what.substr(pos)));
  }
}

std::string to_json_text(const json& doc) { return doc.dump(2) + "\n"; }

void apply_override(json& doc, const std::string& assignment) {
  const std::string where = "--set " + assignment;
  auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError(where + ": expected /json/pointer=value");
  std::string ptr_text = assignment.substr(0, eq), value_text = assignment.substr(eq + 1);
  json::json_pointer ptr;
  try {
    ptr = json::json_pointer(ptr_text);
  } catch (const json::exception&) {
    throw InputError(where + ": '" + ptr_text + "' is not a JSON pointer (it must start with '/')");
  }
  if (ptr.empty()) throw InputError(where + ": cannot replace the whole document");
  json value;
  try {
    value = json::parse(value_text);  // 0.3, true, [1,2], {"a":1}, "quoted"
  } catch (const json::out_of_range&) {
    throw InputError(where + ": '" + value_text + "' is past a double's range (|x| < 1.8e308)");
  } catch (const json::parse_error&) {
    value = value_text;  // anything else is a plain string: --set /experiment=run7
  }
  json::json_pointer parent = ptr.parent_pointer();
  std::string last = ptr.back();
  bool has_parent = false;
  try {
    has_parent = doc.contains(parent);
  } catch (const json::exception&) {  // an array index past any size_t: 999999999999999999999
    has_parent = false;
  }
  if (!has_parent)
    throw InputError(where + ": " + parent.to_string() + " does not exist in the document");
  json& p = doc[parent];
  if (p.is_object()) {
    p[last] = std::move(value);
  } else if (p.is_array()) {
    if (last == "-") { p.push_back(std::move(value)); return; }
    std::size_t idx = 0;
    bool numeric = !last.empty() && last.size() < 19 && last.find_first_not_of("0123456789") == std::string::npos;
    if (numeric) idx = std::stoul(last);
    if (!numeric || idx >= p.size())
      throw InputError(where + ": " + parent.to_string() + " is an array of " + std::to_string(p.size()) +
                       " elements; '" + last + "' is not an index in it (use '-' to append)");
    p[idx] = std::move(value);
  } else {
    throw InputError(where + ": " + parent.to_string() + " is a " + p.type_name() +
                     ", not an object or array");
  }
}

json load_with_overrides(const std::string& path, const std::vector<std::string>& overrides,
                         std::vector<std::string>& errors) {
  json doc = load_document(path);
  for (auto& o : overrides) {
    try {
      apply_override(doc, o);
    } catch (const InputError& e) {
      errors.insert(errors.end(), e.messages.begin(), e.messages.end());
    }
  }
  return doc;
}

}  // namespace grainlab
