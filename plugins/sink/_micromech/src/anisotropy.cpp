#include "grainlab/micromech/anisotropy.hpp"

#include <algorithm>

namespace grainlab::micromech {

Mat3 fabric_tensor(const ContactSet& c) {
  double r[6] = {};  // xx yy zz xy xz yz
  const std::size_t n = c.size();
  for (std::size_t k = 0; k < n; ++k) {
    const double x = c.nx[k], y = c.ny[k], z = c.nz[k];
    r[0] += x * x; r[1] += y * y; r[2] += z * z;
    r[3] += x * y; r[4] += x * z; r[5] += y * z;
  }
  Mat3 R;
  R << r[0], r[3], r[4], r[3], r[1], r[5], r[4], r[5], r[2];
  return n ? Mat3(R / double(n)) : Mat3(Mat3::Zero());
}

Mat3 fabric_anisotropy(const Mat3& R) { return 7.5 * (R - Mat3::Identity() / 3.0); }

void finish_force_anisotropy(ForceAnisotropy& a) {
  if (a.f0 > 0) {
    a.an = 7.5 * (a.Fn - a.f0 * Mat3::Identity() / 3.0) / a.f0;
    a.at = 5.0 * sym(a.Ft) / a.f0;
  } else {
    a.an.setZero();
    a.at.setZero();
  }
}

ForceAnisotropy direct_force_anisotropy(const ContactSet& c, const Mat3& ar) {
  ForceAnisotropy a;
  const std::size_t n = c.size();
  if (n == 0) return a;
  double f0 = 0, Fn[3][3] = {}, Ft[3][3] = {};
  for (std::size_t k = 0; k < n; ++k) {
    const double v[3] = {c.nx[k], c.ny[k], c.nz[k]};
    const double t[3] = {c.tx[k], c.ty[k], c.tz[k]};
    double q = 1.0;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) q += ar(i, j) * v[i] * v[j];
    if (q < kMinDensityFactor) { q = kMinDensityFactor; ++a.floored; }
    const double w = 1.0 / q;
    f0 += w * c.fn[k];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        Fn[i][j] += w * c.fn[k] * v[i] * v[j];
        Ft[i][j] += w * t[i] * v[j];
      }
  }
  a.f0 = f0 / double(n);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      a.Fn(i, j) = Fn[i][j] / double(n);
      a.Ft(i, j) = Ft[i][j] / double(n);
    }
  finish_force_anisotropy(a);
  return a;
}

}  // namespace grainlab::micromech
