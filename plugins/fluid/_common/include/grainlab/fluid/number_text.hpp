#pragma once
// Numbers in the field solvers' error messages in shortest round-trip form: what is
// printed reads back as the value that failed.
#include <charconv>
#include <string>

namespace grainlab::fluid {

inline std::string number(double v) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

}  // namespace grainlab::fluid
