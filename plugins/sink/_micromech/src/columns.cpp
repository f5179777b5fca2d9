#include "grainlab/micromech/columns.hpp"

namespace grainlab::micromech {

void add_principal_values(Columns& c, const std::string& name, const Principal& p) {
  for (int k = 0; k < 3; ++k) c.emplace_back(name + "_" + std::to_string(k + 1), p.values(k));
}

void add_principal_directions(Columns& c, const std::string& name, const Principal& p) {
  static const char* ax[3] = {"x", "y", "z"};
  for (int v : {0, 2})
    for (int k = 0; k < 3; ++k)
      c.emplace_back(name + "_v" + std::to_string(v + 1) + "_" + ax[k], p.vectors(k, v));
}

void add_components(Columns& c, const std::string& name, const Mat3& m) {
  const Mat3 s = sym(m);
  c.emplace_back(name + "_xx", s(0, 0));
  c.emplace_back(name + "_yy", s(1, 1));
  c.emplace_back(name + "_zz", s(2, 2));
  c.emplace_back(name + "_xy", s(0, 1));
  c.emplace_back(name + "_xz", s(0, 2));
  c.emplace_back(name + "_yz", s(1, 2));
}

}  // namespace grainlab::micromech
