// Reading documents (JSON or XML by extension), writing JSON text, and --set overrides.
#include <fstream>
#include <sstream>
#include <vector>

#include "grainlab/errors.hpp"
#include "grainlab/experiment.hpp"
#include "text_checks.hpp"

namespace grainlab {
namespace {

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

}  // namespace

json parse_document(const std::string& text, const std::string& path) {
  if (ends_with(path, ".xml")) return xml_to_json(text, path);
  if (!ends_with(path, ".json"))
    throw InputError(path + ": unknown document type; expected a .json or .xml file");
  detail::check_utf8(text, path);  // the offset of a Latin-1 byte, not a parser's message
  return detail::parse_json_text(text, path);
}

json load_document(const std::string& path) { return parse_document(read_file(path), path); }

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
  detail::check_utf8(value_text, where);  // it ends up in results.h5 and the JSON dumps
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
