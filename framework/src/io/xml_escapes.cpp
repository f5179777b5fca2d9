// XML entity references: only the five predefined ones and numeric character references.
// pugixml left any other (&custom;) in the text as it was, and a DTD could declare them;
// grainlab documents have no DTD, so every other reference is refused with its place.
#include <cctype>
#include <cstdint>

#include "grainlab/errors.hpp"
#include "text_checks.hpp"

namespace grainlab::detail {
namespace {

// What a character reference may name: any code point but NUL and the UTF-16 surrogates.
// Wider than XML 1.0's Char: json_to_xml writes a JSON string's control characters ("\u0001")
// as &#1;, and the round trip is lossless.
bool referable(std::uint32_t c) { return c >= 1 && c <= 0x10FFFF && !(c >= 0xD800 && c <= 0xDFFF); }

void append_utf8(std::string& out, std::uint32_t c) {
  if (c < 0x80) {
    out += char(c);
  } else if (c < 0x800) {
    out += char(0xC0 | (c >> 6));
    out += char(0x80 | (c & 0x3F));
  } else if (c < 0x10000) {
    out += char(0xE0 | (c >> 12));
    out += char(0x80 | ((c >> 6) & 0x3F));
    out += char(0x80 | (c & 0x3F));
  } else {
    out += char(0xF0 | (c >> 18));
    out += char(0x80 | ((c >> 12) & 0x3F));
    out += char(0x80 | ((c >> 6) & 0x3F));
    out += char(0x80 | (c & 0x3F));
  }
}

// The code point of "#233" or "#xE9", or -1.
long long char_ref(const std::string& name) {
  const bool hex = name.size() > 2 && (name[1] == 'x');
  const std::string digits = name.substr(hex ? 2 : 1);
  if (digits.empty() || digits.size() > 8) return -1;
  long long v = 0;
  for (char d : digits) {
    int k = (d >= '0' && d <= '9') ? d - '0' : hex && d >= 'a' && d <= 'f' ? d - 'a' + 10
                                              : hex && d >= 'A' && d <= 'F' ? d - 'A' + 10 : -1;
    if (k < 0) return -1;
    v = v * (hex ? 16 : 10) + k;
  }
  return v;
}

}  // namespace

std::string decode_xml_escapes(const char* raw, std::size_t at, const std::string& text, const std::string& source) {
  const std::string s = raw;
  std::string out;
  out.reserve(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] != '&') {
      out += s[i];
      continue;
    }
    std::size_t semi = i + 1;  // the reference's name runs to its ';'
    while (semi < s.size() && semi - i < 64 && s[semi] != ';' && s[semi] != '&' && s[semi] != '<' &&
           !std::isspace(static_cast<unsigned char>(s[semi])))
      ++semi;
    const std::string where = location(source, text, at + i);
    if (semi >= s.size() || s[semi] != ';' || semi == i + 1)
      throw InputError(where + ": a bare '&'; write it as &amp;");
    const std::string name = s.substr(i + 1, semi - i - 1);
    if (name == "lt") out += '<';
    else if (name == "gt") out += '>';
    else if (name == "amp") out += '&';
    else if (name == "quot") out += '"';
    else if (name == "apos") out += '\'';
    else if (name[0] == '#') {
      const long long c = char_ref(name);
      if (c < 0 || !referable(std::uint32_t(c)))
        throw InputError(where + ": '&" + name + ";' is not a valid character reference");
      append_utf8(out, std::uint32_t(c));
    } else {
      throw InputError(where + ": the entity reference '&" + name +
                       ";' is not allowed; use the characters themselves (UTF-8), &lt; &gt; &amp; &quot; "
                       "&apos; or a numeric reference such as &#233;");
    }
    i = semi;
  }
  return out;
}

}  // namespace grainlab::detail
