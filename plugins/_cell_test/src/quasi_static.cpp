#include "grainlab/cell_test/quasi_static.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

namespace grainlab::cell_test {

double unbalanced_force_index(const SimState& s) {
  const Particles& P = s.particles;
  const std::size_t np = P.size();
  double res = 0;
  for (std::size_t a = 0; a < np; ++a)
    res += P.fx[a] * P.fx[a] + P.fy[a] * P.fy[a] + P.fz[a] * P.fz[a];
  double con = 0;
  std::size_t nc = 0;
  for (const ContactBatch* b : {&s.pp, &s.pw})
    for (std::size_t k = 0; k < b->n; ++k) {
      if (!(b->overlap[k] > 0)) continue;
      const double fx = b->fn[k] * b->nx[k] + b->ftx[k];
      const double fy = b->fn[k] * b->ny[k] + b->fty[k];
      const double fz = b->fn[k] * b->nz[k] + b->ftz[k];
      con += fx * fx + fy * fy + fz * fz;
      ++nc;
    }
  if (nc == 0 || np == 0 || !(con > 0)) return 1.0;
  return std::sqrt(res / double(np)) / std::sqrt(con / double(nc));
}

double mass_median_diameter(const Particles& p) {
  const std::size_t n = p.size();
  if (n == 0) return 0;
  std::vector<std::size_t> idx(n);
  std::iota(idx.begin(), idx.end(), 0);
  std::sort(idx.begin(), idx.end(), [&](auto a, auto b) { return p.radius[a] < p.radius[b]; });
  const double total = std::accumulate(p.mass.begin(), p.mass.end(), 0.0);
  double cum = 0;
  for (std::size_t k : idx) {
    cum += p.mass[k];
    if (cum >= 0.5 * total) return 2 * p.radius[k];
  }
  return 2 * p.radius[idx.back()];
}

double grain_density(const Particles& p) {
  const double v = p.solid_volume();
  return v > 0 ? std::accumulate(p.mass.begin(), p.mass.end(), 0.0) / v : 0.0;
}

double inertial_number(double rate, double d50, double rho, double p_eff) {
  return p_eff > 0 ? std::abs(rate) * d50 * std::sqrt(rho / p_eff) : 0.0;
}

double rate_for_inertial_number(double I, double d50, double rho, double p_eff) {
  return I / (d50 * std::sqrt(rho / p_eff));
}

}  // namespace grainlab::cell_test
