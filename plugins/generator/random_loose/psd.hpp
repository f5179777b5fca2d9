#pragma once
// Particle size distributions given as (diameter, percent passing by mass) tables.
#include <random>
#include <string>
#include <vector>

namespace grainlab::psd {

struct Table {
  std::vector<double> d;        // m, increasing
  std::vector<double> passing;  // percent passing by mass, increasing from 0 to 100
};

// Built-in curves by name; throws std::invalid_argument listing the names.
Table builtin(const std::string& name);
const std::vector<std::string>& builtin_names();
// Checks monotonicity and range; returns "" or what is wrong.
std::string check(const Table& t);

// Draws diameters so that the mass fractions follow the table (number weights ~ mass / d^3
// within fine sub-bins, uniform in d inside a sub-bin).
class Sampler {
 public:
  explicit Sampler(const Table& t, int sub_bins = 200);
  double draw(std::mt19937_64& rng) const;
  double d50() const { return d50_; }
 private:
  std::vector<double> lo_, hi_, cdf_;
  double d50_ = 0;
};

}  // namespace grainlab::psd
