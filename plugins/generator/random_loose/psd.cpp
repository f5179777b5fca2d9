#include "psd.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace grainlab::psd {

// Nevada sand, upscaled ten-fold and truncated to the paper's 0.75-2.5 mm range.
// Source: the paper (Foroutan & Mirghasemi 2019) states the range and the ten-fold scaling
// but its Fig. 3 curve is not in the extracted text; the points follow the published
// Nevada sand gradation (VELACS, Arulmoli et al. 1992: D10 ~ 0.09 mm, D50 ~ 0.15 mm,
// D60 ~ 0.16 mm, Cu ~ 1.8) x 10, with the tails cut at 0.75 and 2.5 mm. d50 = 1.5 mm
// matches the paper's box side / d50 = 25 for its 37.5 mm cell.
Table builtin(const std::string& name) {
  if (name == "nevada_sand_x10")
    return {{0.75e-3, 0.90e-3, 1.10e-3, 1.30e-3, 1.50e-3, 1.65e-3, 1.85e-3, 2.10e-3, 2.50e-3},
            {0.0, 8.0, 22.0, 37.0, 50.0, 62.0, 76.0, 90.0, 100.0}};
  if (name == "uniform_1mm") return {{0.95e-3, 1.05e-3}, {0.0, 100.0}};
  std::string known;
  for (const auto& n : builtin_names()) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown PSD '" + name + "'; built-in: " + known);
}

const std::vector<std::string>& builtin_names() {
  static const std::vector<std::string> n = {"nevada_sand_x10", "uniform_1mm"};
  return n;
}

std::string check(const Table& t) {
  if (t.d.size() < 2 || t.d.size() != t.passing.size())
    return "needs at least two (diameter, percent passing) points";
  for (std::size_t k = 0; k < t.d.size(); ++k) {
    if (!(t.d[k] > 0)) return "diameter " + std::to_string(k) + " must be > 0";
    if (t.passing[k] < 0 || t.passing[k] > 100)
      return "percent passing " + std::to_string(k) + " must be within [0, 100]";
    if (k && !(t.d[k] > t.d[k - 1])) return "diameters must increase (point " + std::to_string(k) + ")";
    if (k && t.passing[k] < t.passing[k - 1])
      return "percent passing must not decrease (point " + std::to_string(k) + ")";
  }
  if (t.passing.front() != 0 || t.passing.back() != 100)
    return "percent passing must start at 0 and end at 100";
  return "";
}

Sampler::Sampler(const Table& t, int sub_bins) {
  const double dmin = t.d.front(), dmax = t.d.back();
  auto passing = [&](double d) {  // piecewise linear in d
    auto it = std::upper_bound(t.d.begin(), t.d.end(), d);
    if (it == t.d.begin()) return 0.0;
    if (it == t.d.end()) return 100.0;
    const std::size_t k = static_cast<std::size_t>(it - t.d.begin());
    const double f = (d - t.d[k - 1]) / (t.d[k] - t.d[k - 1]);
    return t.passing[k - 1] + f * (t.passing[k] - t.passing[k - 1]);
  };
  double total = 0;
  for (int b = 0; b < sub_bins; ++b) {
    const double a = dmin + (dmax - dmin) * b / sub_bins, c = dmin + (dmax - dmin) * (b + 1) / sub_bins;
    const double mass = passing(c) - passing(a);
    const double mid = 0.5 * (a + c);
    total += mass / (mid * mid * mid);
    lo_.push_back(a); hi_.push_back(c); cdf_.push_back(total);
  }
  for (double& v : cdf_) v /= total;
  // d50 by mass
  for (double d = dmin; d <= dmax; d += (dmax - dmin) / 10000)
    if (passing(d) >= 50) { d50_ = d; break; }
}

double Sampler::draw(std::mt19937_64& rng) const {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double x = u(rng);
  const std::size_t b = static_cast<std::size_t>(std::lower_bound(cdf_.begin(), cdf_.end(), x) - cdf_.begin());
  const std::size_t k = std::min(b, lo_.size() - 1);
  return lo_[k] + u(rng) * (hi_[k] - lo_[k]);
}

}  // namespace grainlab::psd
