#include "param_format.hpp"

#include <cmath>
#include <cstdio>

namespace grainlab {

std::string fmt_num(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.12g", x);
  return buf;
}

std::string describe(const json& v) {
  std::string text = v.dump();
  if (text.size() > 40) text = text.substr(0, 37) + "...";
  switch (v.type()) {
    case json::value_t::null: return "null";
    case json::value_t::boolean: return "boolean " + text;
    case json::value_t::string: return "string " + text;
    case json::value_t::array: return "an array " + text;
    case json::value_t::object: return "an object " + text;
    default: return "number " + text;
  }
}

std::string join_list(const std::vector<std::string>& items) {
  std::string s;
  for (auto& i : items) s += (s.empty() ? "" : ", ") + i;
  return s;
}

std::string unit_text(const ParamDecl& d) {
  return d.unit.empty() || d.unit == "1" ? std::string("dimensionless") : d.unit;
}

bool integral(double x) { return std::isfinite(x) && std::floor(x) == x && std::fabs(x) < 9.2e18; }

}  // namespace grainlab
