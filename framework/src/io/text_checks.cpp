// UTF-8 well-formedness of a whole document, before any parser sees it: an XML file saved
// as Latin-1 was read byte for byte and failed later, writing results, with a library
// message and exit 1; every reader now refuses it up front with the byte offset.
#include "text_checks.hpp"

#include <cstdio>

#include "grainlab/errors.hpp"

namespace grainlab::detail {

std::string line_col(const std::string& text, std::size_t byte) {
  std::size_t line = 1, col = 1;
  for (std::size_t i = 0; i < byte && i < text.size(); ++i) {
    if (text[i] == '\n') { ++line; col = 1; } else { ++col; }
  }
  return std::to_string(line) + ":" + std::to_string(col);
}

std::string location(const std::string& source, const std::string& text, std::size_t byte) {
  return source + ":" + line_col(text, byte) + " (byte " + std::to_string(byte) + ")";
}

namespace {

// Length of the well-formed UTF-8 sequence at text[i], or 0 (RFC 3629, table 3-7).
std::size_t sequence_length(const unsigned char* s, std::size_t left) {
  const unsigned char b = s[0];
  if (b < 0x80) return 1;
  std::size_t n;
  unsigned char lo = 0x80, hi = 0xBF;  // the allowed range of the second byte
  if (b >= 0xC2 && b <= 0xDF) n = 2;
  else if (b >= 0xE0 && b <= 0xEF) {
    n = 3;
    if (b == 0xE0) lo = 0xA0;        // overlong
    if (b == 0xED) hi = 0x9F;        // surrogates
  } else if (b >= 0xF0 && b <= 0xF4) {
    n = 4;
    if (b == 0xF0) lo = 0x90;        // overlong
    if (b == 0xF4) hi = 0x8F;        // past U+10FFFF
  } else {
    return 0;
  }
  if (left < n || s[1] < lo || s[1] > hi) return 0;
  for (std::size_t k = 2; k < n; ++k)
    if (s[k] < 0x80 || s[k] > 0xBF) return 0;
  return n;
}

}  // namespace

void check_utf8(const std::string& text, const std::string& source) {
  const auto* s = reinterpret_cast<const unsigned char*>(text.data());
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t n = sequence_length(s + i, text.size() - i);
    if (n > 0) {
      i += n;
      continue;
    }
    char hex[8];
    std::snprintf(hex, sizeof hex, "0x%02X", s[i]);
    // A lone byte 0xA0-0xFF between ASCII is what Latin-1 (ISO-8859-1, Windows-1252) text looks like.
    const bool latin1 = s[i] >= 0xA0 && (i + 1 == text.size() || s[i + 1] < 0x80);
    throw InputError(location(source, text, i) + ": invalid UTF-8 (byte " + hex + ")" +
                     (latin1 ? "; the file looks like Latin-1 text: save it as UTF-8 (iconv -f latin1 -t utf-8)"
                             : "; save the file as UTF-8"));
  }
}

}  // namespace grainlab::detail
