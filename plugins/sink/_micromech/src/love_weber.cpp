#include "grainlab/micromech/love_weber.hpp"

#include <stdexcept>

namespace grainlab::micromech {

Mat3 love_weber(const ContactSet& c, double volume) {
  if (!(volume > 0)) throw std::invalid_argument("love_weber: volume must be > 0");
  double s[3][3] = {};
  const std::size_t n = c.size();
  for (std::size_t k = 0; k < n; ++k) {
    const double f[3] = {c.fn[k] * c.nx[k] + c.tx[k], c.fn[k] * c.ny[k] + c.ty[k],
                         c.fn[k] * c.nz[k] + c.tz[k]};
    const double b[3] = {c.bx[k], c.by[k], c.bz[k]};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) s[i][j] += f[i] * b[j];
  }
  Mat3 m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m(i, j) = s[i][j] / volume;
  return m;
}

}  // namespace grainlab::micromech
