// The XML syntax of the document model. Lossless both ways; the rules are documented in
// docs/experiment-graph.md ("XML syntax"):
//   object  -> one child element per key (<entry key="..."> when the key is no XML name)
//   array   -> type="array" with <item> children; all-number arrays: type="numbers", "1 2.5 3"
//   number/boolean -> text (1, 2.5, true); strings are text too, marked type="string" when
//   the text would read as a number or boolean; null -> type="null"; empty object/array
//   -> type="object"/type="array" with no children.
#include <pugixml.hpp>
#include <algorithm>
#include <cctype>
#include <cstring>
#include <regex>
#include <sstream>

#include "grainlab/errors.hpp"
#include "grainlab/experiment.hpp"
#include "text_checks.hpp"

namespace grainlab {
namespace {

const char* kRoot = "grainlab";

bool is_number_literal(const std::string& s) {
  static const std::regex re(R"(-?(0|[1-9][0-9]*)(\.[0-9]+)?([eE][+-]?[0-9]+)?)");
  return std::regex_match(s, re);
}

// Keys usable as element names: letters, digits, _ . - ; not starting with a digit, '.',
// '-' or "xml"; "entry"/"item" stay usable because their meaning depends on the parent.
bool is_xml_name(const std::string& k) {
  static const std::regex re(R"([A-Za-z_][A-Za-z0-9_.-]*)");
  if (!std::regex_match(k, re)) return false;
  return !(k.size() >= 3 && (k[0] == 'x' || k[0] == 'X') && (k[1] == 'm' || k[1] == 'M') &&
           (k[2] == 'l' || k[2] == 'L'));
}

// ---- JSON -> XML ---------------------------------------------------------------------

void write_value(pugi::xml_node node, const json& v);

void write_object(pugi::xml_node node, const json& v) {
  if (v.empty()) {
    node.append_attribute("type") = "object";
    return;
  }
  for (auto it = v.begin(); it != v.end(); ++it) {
    pugi::xml_node child;
    if (is_xml_name(it.key())) {
      child = node.append_child(it.key().c_str());
    } else {
      child = node.append_child("entry");
      child.append_attribute("key") = it.key().c_str();
    }
    write_value(child, it.value());
  }
}

void write_value(pugi::xml_node node, const json& v) {
  switch (v.type()) {
    case json::value_t::object: write_object(node, v); break;
    case json::value_t::array: {
      bool numbers = !v.empty();
      for (auto& e : v) numbers = numbers && e.is_number();
      if (numbers) {
        node.append_attribute("type") = "numbers";
        std::string text;
        for (auto& e : v) text += (text.empty() ? "" : " ") + e.dump();
        node.text() = text.c_str();
      } else {
        node.append_attribute("type") = "array";
        for (auto& e : v) write_value(node.append_child("item"), e);
      }
      break;
    }
    case json::value_t::null: node.append_attribute("type") = "null"; break;
    case json::value_t::string: {
      const auto& s = v.get_ref<const std::string&>();
      if (is_number_literal(s) || s == "true" || s == "false") node.append_attribute("type") = "string";
      if (!s.empty()) node.append_child(pugi::node_pcdata).set_value(s.c_str());
      break;
    }
    default: node.text() = v.dump().c_str(); break;  // numbers (shortest round-trip form), booleans
  }
}

// ---- XML -> JSON ---------------------------------------------------------------------

struct Reader {
  const std::string& text;
  const std::string& source;
  const char* base;  // pugixml's copy of `text`: a value's pointer minus base is its offset

  // Text or an attribute value as written, its entity references replaced (or refused).
  std::string decoded(const char* raw) const {
    if (!std::strchr(raw, '&')) return raw;  // the common case, and "" need not be in the buffer
    return detail::decode_xml_escapes(raw, static_cast<std::size_t>(raw - base), text, source);
  }
  std::string attr(pugi::xml_node n, const char* name) const { return decoded(n.attribute(name).value()); }

  [[noreturn]] void fail(pugi::xml_node n, const std::string& msg) const {
    std::ptrdiff_t off = n.offset_debug();
    std::size_t line = 1;
    for (std::ptrdiff_t i = 0; i < off && i < static_cast<std::ptrdiff_t>(text.size()); ++i)
      line += text[static_cast<std::size_t>(i)] == '\n';
    throw InputError(source + ":" + std::to_string(line) + ": <" + n.name() + ">: " + msg);
  }

  std::string own_text(pugi::xml_node n) const {
    std::string s;
    for (auto c : n.children())
      if (c.type() == pugi::node_pcdata) s += decoded(c.value());
      else if (c.type() == pugi::node_cdata) s += c.value();  // CDATA holds no references
    return s;
  }

  bool has_elements(pugi::xml_node n) const {
    for (auto c : n.children())
      if (c.type() == pugi::node_element) return true;
    return false;
  }

  json number(pugi::xml_node n, const std::string& s) const {
    if (!is_number_literal(s)) fail(n, "'" + s + "' is not a number");
    return json::parse(s);
  }

  // Nesting past 256 levels is refused (the reading recurses; 30,000 overflowed the stack).
  json read(pugi::xml_node n, int depth = 0) const {
    if (depth > 256) fail(n, "nested more than 256 levels deep");
    std::string type = attr(n, "type");
    for (auto a : n.attributes()) {
      std::string an = a.name();
      if (an != "type" && an != "key") fail(n, "unexpected attribute '" + an + "' (only type and key are used)");
    }
    bool elements = has_elements(n);
    std::string s = own_text(n);
    auto no_elements = [&] {
      if (elements) fail(n, "a " + type + " value cannot have child elements");
    };
    if (type == "object" || (type.empty() && elements)) {
      if (elements && s.find_first_not_of(" \t\r\n") != std::string::npos)
        fail(n, "mixed text and child elements; an object has only child elements");
      json o = json::object();
      for (auto c : n.children()) {
        if (c.type() != pugi::node_element) continue;
        std::string key = c.name();
        if (key == "entry" && c.attribute("key")) key = attr(c, "key");
        else if (c.attribute("key")) fail(c, "the key attribute belongs on <entry> elements only");
        if (o.contains(key)) fail(c, "key '" + key + "' appears twice");
        o[key] = read(c, depth + 1);
      }
      return o;
    }
    if (type == "array") {
      if (s.find_first_not_of(" \t\r\n") != std::string::npos) fail(n, "an array holds <item> elements, not text");
      json a = json::array();
      for (auto c : n.children()) {
        if (c.type() != pugi::node_element) continue;
        if (std::string(c.name()) != "item") fail(c, "array elements must be <item>");
        a.push_back(read(c, depth + 1));
      }
      return a;
    }
    if (type == "numbers") {
      no_elements();
      json a = json::array();
      std::istringstream ss(s);
      for (std::string tok; ss >> tok;) a.push_back(number(n, tok));
      return a;
    }
    if (type == "null") {
      no_elements();
      if (!s.empty()) fail(n, "a null value has no text");
      return nullptr;
    }
    if (type == "string") { no_elements(); return s; }
    if (type == "number" || type == "integer") { no_elements(); return number(n, s); }
    if (type == "boolean") {
      no_elements();
      if (s != "true" && s != "false") fail(n, "'" + s + "' is not true or false");
      return s == "true";
    }
    if (!type.empty())
      fail(n, "unknown type '" + type + "' (object, array, numbers, string, number, boolean, null)");
    if (is_number_literal(s)) return json::parse(s);
    if (s == "true" || s == "false") return s == "true";
    return s;
  }
};

}  // namespace

std::string json_to_xml(const json& doc) {
  pugi::xml_document x;
  auto decl = x.append_child(pugi::node_declaration);
  decl.append_attribute("version") = "1.0";
  decl.append_attribute("encoding") = "UTF-8";
  write_value(x.append_child(kRoot), doc);
  std::ostringstream out;
  x.save(out, "  ", pugi::format_indent, pugi::encoding_utf8);
  return out.str();
}

namespace {

// Before the elements: no DTD (it is where entities are declared) and no encoding other
// than UTF-8 declared (the text is read as UTF-8; a Latin-1 file would be misread).
void check_prolog(const pugi::xml_document& x, const std::string& text, const std::string& source) {
  for (auto n : x.children()) {
    const auto at = static_cast<std::size_t>(std::max<std::ptrdiff_t>(0, n.offset_debug()));
    if (n.type() == pugi::node_doctype)
      throw InputError(detail::location(source, text, at) +
                       ": a <!DOCTYPE> (DTD, entity declarations) is not allowed in a grainlab document; remove it");
    if (n.type() == pugi::node_declaration && n.attribute("encoding")) {
      std::string enc = n.attribute("encoding").value();
      for (auto& ch : enc) ch = char(std::tolower(static_cast<unsigned char>(ch)));
      if (enc != "utf-8" && enc != "utf8")
        throw InputError(detail::location(source, text, at) + ": the document declares encoding '" +
                         n.attribute("encoding").value() +
                         "'; grainlab reads UTF-8 only: convert the file (iconv -t utf-8) and declare encoding=\"UTF-8\"");
    }
  }
}

}  // namespace

json xml_to_json(const std::string& xml_text, const std::string& source_name) {
  detail::check_utf8(xml_text, source_name);
  pugi::xml_document x;
  // Keep whitespace-only strings and carriage returns: the mapping is lossless. Entity
  // references are replaced by decode_xml_escapes, which refuses all but the predefined
  // ones; the declaration and a DTD are parsed to be checked.
  unsigned opts = (pugi::parse_default & ~pugi::parse_eol & ~pugi::parse_escapes) | pugi::parse_ws_pcdata_single |
                  pugi::parse_declaration | pugi::parse_doctype;
  auto res = x.load_buffer(xml_text.data(), xml_text.size(), opts, pugi::encoding_utf8);
  if (!res) {
    std::size_t line = 1;
    for (std::ptrdiff_t i = 0; i < res.offset && i < static_cast<std::ptrdiff_t>(xml_text.size()); ++i)
      line += xml_text[static_cast<std::size_t>(i)] == '\n';
    throw InputError(source_name + ":" + std::to_string(line) + ": invalid XML: " + res.description());
  }
  check_prolog(x, xml_text, source_name);
  pugi::xml_node root = x.document_element();
  if (!root) throw InputError(source_name + ": the root element must be <" + std::string(kRoot) + "> (found none)");
  const Reader reader{xml_text, source_name, root.name() - root.offset_debug()};
  if (std::string(root.name()) != kRoot) reader.fail(root, "the root element must be <" + std::string(kRoot) + ">");
  return reader.read(root);
}

}  // namespace grainlab
