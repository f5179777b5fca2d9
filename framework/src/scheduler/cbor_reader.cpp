// CBOR bytes into the document model with bounded nesting. nlohmann's CBOR reader recurses
// once per nested array or map: fuzz_checkpoint found checkpoints of ~20 kB, nested arrays
// all the way down, that overflowed the stack (ASan: stack-overflow). This SAX wrapper
// builds the same DOM and stops the reader at kMaxDepth, before its recursion is deep.
#include <nlohmann/json.hpp>

#include "checkpoint.hpp"
#include "grainlab/errors.hpp"

namespace grainlab::detail {
namespace {

// A real checkpoint nests its experiment (<= 256 levels, document.cpp) two levels down.
constexpr std::size_t kMaxDepth = 512;

struct BoundedDom {
  nlohmann::detail::json_sax_dom_parser<json> dom;
  std::size_t depth = 0;
  bool too_deep = false;

  explicit BoundedDom(json& out) : dom(out, true) {}
  bool open() { return !(too_deep = ++depth > kMaxDepth); }
  bool null() { return dom.null(); }
  bool boolean(bool v) { return dom.boolean(v); }
  bool number_integer(json::number_integer_t v) { return dom.number_integer(v); }
  bool number_unsigned(json::number_unsigned_t v) { return dom.number_unsigned(v); }
  bool number_float(json::number_float_t v, const json::string_t& s) { return dom.number_float(v, s); }
  bool string(json::string_t& v) { return dom.string(v); }
  bool binary(json::binary_t& v) { return dom.binary(v); }
  bool start_object(std::size_t n) { return open() && dom.start_object(n); }
  bool key(json::string_t& k) { return dom.key(k); }
  bool end_object() { --depth; return dom.end_object(); }
  bool start_array(std::size_t n) { return open() && dom.start_array(n); }
  bool end_array() { --depth; return dom.end_array(); }
  bool parse_error(std::size_t at, const std::string& token, const nlohmann::detail::exception& e) {
    return dom.parse_error(at, token, e);  // throws e
  }
};

}  // namespace

json cbor_to_json(const std::vector<std::uint8_t>& bytes, const std::string& name) {
  json out;
  BoundedDom sax(out);
  const bool ok = json::sax_parse(bytes.begin(), bytes.end(), &sax, json::input_format_t::cbor);
  if (sax.too_deep)
    throw InputError(name + ": not a grainlab checkpoint (nested more than " + std::to_string(kMaxDepth) +
                     " levels deep)");
  if (!ok) throw InputError(name + ": not a grainlab checkpoint (unreadable CBOR)");
  return out;
}

}  // namespace grainlab::detail
