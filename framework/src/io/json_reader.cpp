// JSON text into the document model, refusing what the parser would accept silently or
// die on, each with its place: nesting past kMaxDepth (a recursive descent deeper than that
// overflowed the stack at 1e5 levels: found at its byte), a key given twice in one object
// (the parser kept the last: named by its JSON pointer), numbers past a double (1e400: at
// the byte of the number).
#include <set>
#include <vector>

#include "grainlab/errors.hpp"
#include "grainlab/experiment.hpp"
#include "text_checks.hpp"

namespace grainlab::detail {
namespace {

constexpr std::size_t kMaxDepth = 256;

// The byte where [ / { nesting first reaches kMaxDepth (strings skipped), or npos.
std::size_t too_deep_at(const std::string& text) {
  std::size_t depth = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\') ++i;
      else if (c == '"') in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth >= kMaxDepth) return i;
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
  return std::string::npos;
}

std::string esc(const std::string& key) {
  std::string s;
  for (char c : key) s += c == '~' ? "~0" : c == '/' ? "~1" : std::string(1, c);
  return s;
}

// One open object or array while parsing: where the parser is, for the pointer.
struct Frame {
  bool array = false;
  std::size_t index = 0;  // arrays: the element being read
  std::string key;        // objects: the key being read
  std::set<std::string> keys;
};

std::string pointer(const std::vector<Frame>& frames) {
  std::string p;
  for (const auto& f : frames) p += "/" + (f.array ? std::to_string(f.index) : esc(f.key));
  return p;
}

}  // namespace

json parse_json_text(const std::string& text, const std::string& path) {
  if (const auto at = too_deep_at(text); at != std::string::npos)  // before the parser recurses that deep
    throw InputError(location(path, text, at) + ": invalid JSON: nested more than " + std::to_string(kMaxDepth) +
                     " levels deep");
  std::vector<Frame> frames;
  std::string problem;
  auto element_done = [&] {
    if (!frames.empty() && frames.back().array) ++frames.back().index;
  };
  auto cb = [&](int, json::parse_event_t ev, json& parsed) {
    switch (ev) {
      case json::parse_event_t::object_start: frames.push_back({}); break;
      case json::parse_event_t::array_start:
        frames.emplace_back();
        frames.back().array = true;
        break;
      case json::parse_event_t::object_end:
      case json::parse_event_t::array_end:
        if (!frames.empty()) frames.pop_back();
        element_done();
        break;
      case json::parse_event_t::key:
        if (!frames.empty()) {
          frames.back().key = parsed.get<std::string>();
          if (problem.empty() && !frames.back().keys.insert(frames.back().key).second)
            problem = pointer(frames) + ": invalid JSON: key '" + frames.back().key + "' appears twice in one object";
        }
        break;
      case json::parse_event_t::value: element_done(); break;
    }
    return true;
  };
  try {
    json doc = json::parse(text, cb);
    if (!problem.empty()) throw InputError(path + ": " + problem);
    return doc;
  } catch (const json::out_of_range& e) {  // a number past double's range: 1e400
    const std::string what = e.what();
    const auto q = what.find('\'');
    const std::string number = q == std::string::npos ? "" : what.substr(q + 1, what.find('\'', q + 1) - q - 1);
    const auto at = number.empty() ? std::string::npos : text.find(number);
    throw InputError((at == std::string::npos ? path : location(path, text, at)) + ": invalid JSON: " +
                     what.substr(what.find(']') + 2) + "; numbers must fit a double (|x| < 1.8e308)");
  } catch (const json::parse_error& e) {
    // nlohmann reports the byte after the offending token; point at the token itself.
    const std::size_t at = e.byte > 0 ? e.byte - 1 : 0;
    const std::string what = e.what();
    const auto pos = what.find("syntax error");
    throw InputError(path + ":" + line_col(text, at) + ": invalid JSON: " +
                     (pos == std::string::npos ? what : what.substr(pos)));
  }
}

}  // namespace grainlab::detail
