#pragma once
// Checks on a document's raw text shared by the JSON and XML readers (text_checks.cpp,
// xml_escapes.cpp). Each failure is an InputError naming the file, line, column and byte.
#include <cstddef>
#include <string>

#include "grainlab/params.hpp"  // json

namespace grainlab::detail {

// "12:7" (1-based line and column) of a byte offset.
std::string line_col(const std::string& text, std::size_t byte);

// "FILE:LINE:COL (byte N)": where a problem is, for messages.
std::string location(const std::string& source, const std::string& text, std::size_t byte);

// Throws unless `text` is well-formed UTF-8 (no overlong forms, surrogates or code points
// past U+10FFFF); Latin-1 text gets its own hint.
void check_utf8(const std::string& text, const std::string& source);

// JSON text as the document model (json_reader.cpp): InputError for a syntax error, nesting
// past 256 levels, a key twice in one object or a number past a double, each with its place.
json parse_json_text(const std::string& text, const std::string& source);

// An XML attribute value or text as written (entities not yet replaced), decoded: the five
// predefined entities and numeric character references; anything else (&custom;, a bare &)
// throws. `at` is the raw value's byte offset in `text`, for the location.
std::string decode_xml_escapes(const char* raw, std::size_t at, const std::string& text, const std::string& source);

}  // namespace grainlab::detail
