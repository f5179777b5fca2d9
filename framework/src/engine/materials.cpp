#include <limits>

#include "grainlab/component.hpp"
#include "grainlab/errors.hpp"
#include "grainlab/state.hpp"

namespace grainlab {

int Materials::index(const std::string& name) const {
  for (std::size_t k = 0; k < names.size(); ++k)
    if (names[k] == name) return static_cast<int>(k);
  return -1;
}

double Materials::get(std::size_t m, const std::string& key) const {
  if (m >= names.size()) throw InputError("/materials: no material with index " + std::to_string(m));
  const json& p = props[m];
  if (!p.contains(key) || !p.at(key).is_number())
    throw InputError("/materials/" + names[m] + "/" + key +
                     ": missing; this contact model needs it (a number)");
  return p.at(key).get<double>();
}

bool Materials::rigid(std::size_t m) const {
  if (m >= names.size()) return false;
  const json& p = props[m];
  return p.contains("rigid") && p.at("rigid").is_boolean() && p.at("rigid").get<bool>();
}

const MaterialPair* Materials::pair_setting(std::size_t a, std::size_t b, const std::string& key) const {
  for (const MaterialPair& p : pairs)
    if (((p.a == a && p.b == b) || (p.a == b && p.b == a)) && p.props.contains(key)) return &p;
  return nullptr;
}

double Materials::get_or(std::size_t m, const std::string& key, double fallback) const {
  if (m >= names.size()) return fallback;
  const json& p = props[m];
  if (!p.contains(key) || !p.at(key).is_number()) return fallback;
  return p.at(key).get<double>();
}

}  // namespace grainlab
