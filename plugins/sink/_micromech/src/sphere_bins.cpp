#include "grainlab/micromech/sphere_bins.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace grainlab::micromech {

namespace {
// 6-point Gauss-Legendre on [-1, 1]: exact for the bin moments to ~1e-15 on 10-degree bins.
constexpr std::array<double, 6> kGx = {-0.9324695142031521, -0.6612093864662645,
                                       -0.2386191860831969, 0.2386191860831969,
                                       0.6612093864662645,  0.9324695142031521};
constexpr std::array<double, 6> kGw = {0.1713244923791704, 0.3607615730481386,
                                       0.4679139345726910, 0.4679139345726910,
                                       0.3607615730481386, 0.1713244923791704};
}  // namespace

SphereBins::SphereBins(int polar_axis, int n_azimuth, int n_polar)
    : axis_(polar_axis), na_(n_azimuth), np_(n_polar) {
  if (axis_ < 0 || axis_ > 2) throw std::invalid_argument("SphereBins: polar_axis must be 0, 1 or 2");
  if (na_ < 1 || np_ < 1) throw std::invalid_argument("SphereBins: bin counts must be >= 1");
  const double pi = std::numbers::pi;
  dphi_ = 2 * pi / na_;
  dtheta_ = pi / np_;
  const std::size_t n = std::size_t(na_) * std::size_t(np_);
  omega_.resize(n);
  m1_.assign(n, Vec3::Zero());
  m2_.assign(n, Mat3::Zero());
  for (int it = 0; it < np_; ++it) {
    const double t0 = it * dtheta_, t1 = t0 + dtheta_;
    for (int ip = 0; ip < na_; ++ip) {
      const double p0 = ip * dphi_, p1 = p0 + dphi_;
      const std::size_t g = std::size_t(it) * na_ + ip;
      omega_[g] = dphi_ * (std::cos(t0) - std::cos(t1));
      for (int a = 0; a < 6; ++a) {
        const double th = 0.5 * (t0 + t1) + 0.5 * dtheta_ * kGx[a];
        for (int b = 0; b < 6; ++b) {
          const double ph = 0.5 * (p0 + p1) + 0.5 * dphi_ * kGx[b];
          const double w = kGw[a] * kGw[b] * 0.25 * dtheta_ * dphi_ * std::sin(th);
          const Vec3 v = to_global(std::cos(th), std::cos(ph) * std::sin(th),
                                   std::sin(ph) * std::sin(th));
          m1_[g] += w * v;
          m2_[g] += w * v * v.transpose();
        }
      }
    }
  }
}

Vec3 SphereBins::to_global(double l1, double l2, double l3) const {
  Vec3 v;
  v(axis_) = l1;
  v((axis_ + 1) % 3) = l2;
  v((axis_ + 2) % 3) = l3;
  return v;
}

std::size_t SphereBins::index(double x, double y, double z) const {
  const double g[3] = {x, y, z};
  // "+ 0.0" turns -0.0 into +0.0: on the polar axis itself phi is undefined, and the
  // bin must not depend on the sign of a zero (as it would through atan2).
  const double l1 = g[axis_], l2 = g[(axis_ + 1) % 3] + 0.0, l3 = g[(axis_ + 2) % 3] + 0.0;
  const double th = std::acos(std::clamp(l1, -1.0, 1.0));
  double ph = std::atan2(l3, l2);
  if (ph < 0) ph += 2 * std::numbers::pi;
  const int it = std::min(int(th / dtheta_), np_ - 1);
  const int ip = std::min(int(ph / dphi_), na_ - 1);
  return std::size_t(it) * na_ + ip;
}

Vec3 SphereBins::centre(std::size_t g) const {
  const double th = (double(g / na_) + 0.5) * dtheta_;
  const double ph = (double(g % na_) + 0.5) * dphi_;
  return to_global(std::cos(th), std::cos(ph) * std::sin(th), std::sin(ph) * std::sin(th));
}

BinSums accumulate(const SphereBins& bins, const ContactSet& c) {
  BinSums s;
  const std::size_t nb = bins.size();
  for (auto* v : {&s.count, &s.fn, &s.ft_mag, &s.ftx, &s.fty, &s.ftz}) v->assign(nb, 0.0);
  const std::size_t n = c.size();
  for (std::size_t k = 0; k < n; ++k) {
    const double tm = std::sqrt(c.tx[k] * c.tx[k] + c.ty[k] * c.ty[k] + c.tz[k] * c.tz[k]);
    for (int sign : {1, -1}) {
      const std::size_t g = bins.index(sign * c.nx[k], sign * c.ny[k], sign * c.nz[k]);
      s.count[g] += 1;
      s.fn[g] += c.fn[k];
      s.ft_mag[g] += tm;
      s.ftx[g] += sign * c.tx[k];
      s.fty[g] += sign * c.ty[k];
      s.ftz[g] += sign * c.tz[k];
    }
  }
  s.contacts = n;
  return s;
}

OrientationHistograms histograms(const SphereBins& bins, const BinSums& s) {
  OrientationHistograms h;
  const std::size_t nb = bins.size();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  h.normals.assign(nb, 0.0);
  h.mean_fn.assign(nb, nan);
  h.mean_ft.assign(nb, nan);
  const double total = 2.0 * double(s.contacts);
  for (std::size_t g = 0; g < nb; ++g) {
    if (s.count[g] <= 0) continue;
    h.normals[g] = s.count[g] / (total * bins.solid_angle(g));
    h.mean_fn[g] = s.fn[g] / s.count[g];
    h.mean_ft[g] = s.ft_mag[g] / s.count[g];
  }
  return h;
}

ForceAnisotropy binned_force_anisotropy(const SphereBins& bins, const BinSums& s) {
  ForceAnisotropy a;
  const std::size_t nb = bins.size();
  double covered = 0, fn_cov = 0;
  for (std::size_t g = 0; g < nb; ++g) {
    if (s.count[g] > 0) {
      covered += bins.solid_angle(g);
      fn_cov += s.fn[g] / s.count[g] * bins.solid_angle(g);
    } else {
      ++a.empty_bins;
    }
  }
  if (covered <= 0) return a;
  const double fill = fn_cov / covered;  // mean fn over the covered solid angle
  const double inv4pi = 1.0 / (4.0 * std::numbers::pi);
  for (std::size_t g = 0; g < nb; ++g) {
    const bool has = s.count[g] > 0;
    const double fn = has ? s.fn[g] / s.count[g] : fill;
    a.f0 += inv4pi * fn * bins.solid_angle(g);
    a.Fn += inv4pi * fn * bins.second_moment(g);
    if (has) {
      const Vec3 t(s.ftx[g] / s.count[g], s.fty[g] / s.count[g], s.ftz[g] / s.count[g]);
      a.Ft += inv4pi * t * bins.first_moment(g).transpose();
    }
  }
  finish_force_anisotropy(a);
  return a;
}

}  // namespace grainlab::micromech
