#pragma once
// Arrays of doubles in a component's checkpoint (Component::save / load): the doubles' bytes
// as a JSON binary, so a resumed run restores them bit for bit and a mesh of 10^5 cells does
// not go through 10^5 JSON numbers.
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <vector>

#include "grainlab/errors.hpp"
#include "grainlab/params.hpp"

namespace grainlab {

inline json binary_array(std::span<const double> v) {
  std::vector<std::uint8_t> bytes(v.size() * sizeof(double));
  if (!v.empty()) std::memcpy(bytes.data(), v.data(), bytes.size());
  return json::binary(std::move(bytes));
}

// The array under j[key]; `what` names the owner in the error (a checkpoint of another
// experiment or a damaged file).
inline std::vector<double> array_from_binary(const json& j, const std::string& key, const std::string& what) {
  if (!j.contains(key) || !j.at(key).is_binary())
    throw InputError("checkpoint: " + what + " has no array '" + key + "'; resume from a checkpoint of this experiment");
  const auto& bytes = j.at(key).get_binary();
  if (bytes.size() % sizeof(double) != 0)
    throw InputError("checkpoint: " + what + "/" + key + " holds " + std::to_string(bytes.size()) +
                     " bytes, not a whole number of doubles");
  std::vector<double> v(bytes.size() / sizeof(double));
  if (!v.empty()) std::memcpy(v.data(), bytes.data(), bytes.size());
  return v;
}

}  // namespace grainlab
