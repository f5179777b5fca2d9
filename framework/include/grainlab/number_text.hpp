#pragma once
// Numbers in messages and labels in shortest round-trip form: what is printed reads back
// as the value itself (-1e-09, not "-0.000000").
#include <charconv>
#include <string>

namespace grainlab {

inline std::string number_text(double v) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

}  // namespace grainlab
