#include "grainlab/micromech/sff.hpp"

#include <cmath>
#include <stdexcept>

namespace grainlab::micromech {

SffScale sff_scale(const ContactSet& c, double volume) {
  if (!(volume > 0)) throw std::invalid_argument("sff_scale: volume must be > 0");
  SffScale s;
  const std::size_t n = c.size();
  if (n == 0) return s;
  double sum_b = 0;
  for (std::size_t k = 0; k < n; ++k)
    sum_b += std::sqrt(c.bx[k] * c.bx[k] + c.by[k] * c.by[k] + c.bz[k] * c.bz[k]);
  s.m_v = 2.0 * double(n) / volume;
  s.l0 = 0.5 * sum_b / double(n);
  return s;
}

Mat3 sff_stress(const SffScale& s, double f0, const Mat3& ar, const Mat3& an, const Mat3& at) {
  const Mat3 I = Mat3::Identity();
  const double scalar = (an - at).cwiseProduct(ar).sum();
  const Mat3 bracket = I + 0.4 * (ar + an + 1.5 * at) +
                       (2.0 / 35.0) * (scalar * I + (4.0 * an + 3.0 * at) * ar);
  return (s.m_v * f0 * s.l0 / 3.0) * bracket;
}

}  // namespace grainlab::micromech
