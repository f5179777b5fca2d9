#pragma once
// Synthetic contact sets drawn from the second-order distributions of Rothenburg &
// Bathurst, with known a^r, a^n, a^t:
//   normals  ~ E(n) = (1/4pi)(1 + a^r:nn)          (rejection sampling)
//   fn       = f0 (1 + a^n:nn) * m,  m ~ U[0.5, 1.5] (mean 1: scatter about the mean force)
//   t        = f0 (a^t n - (a^t:nn) n) + g,  g a zero-mean tangential scatter
//   b        = l n, l = 2 r (1 - 1e-3 u): equal spheres with small overlaps
#include <cmath>
#include <random>

#include "grainlab/micromech/contact_set.hpp"
#include "grainlab/micromech/tensors.hpp"

namespace synth {

using grainlab::micromech::ContactSet;
using grainlab::micromech::Mat3;
using grainlab::micromech::Vec3;

struct Model {
  Mat3 ar = Mat3::Zero(), an = Mat3::Zero(), at = Mat3::Zero();
  double f0 = 1.0;
  double t_scatter = 0.1;  // std of each tangential scatter component, in units of f0
  double radius = 1.0;
};

inline Vec3 random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> g(0, 1);
  Vec3 v(g(rng), g(rng), g(rng));
  return v.normalized();
}

inline ContactSet draw(const Model& m, std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> g(0, 1);
  const double emax = 1.0 + std::max(0.0, Eigen::SelfAdjointEigenSolver<Mat3>(m.ar).eigenvalues().maxCoeff());
  ContactSet c;
  c.reserve(n);
  while (c.size() < n) {
    const Vec3 v = random_unit(rng);
    const double dens = 1.0 + v.dot(m.ar * v);
    if (u(rng) * emax > dens) continue;
    const double fn = m.f0 * (1.0 + v.dot(m.an * v)) * (0.5 + u(rng));
    Vec3 t = m.f0 * (m.at * v - v.dot(m.at * v) * v);
    Vec3 s(g(rng), g(rng), g(rng));
    s -= s.dot(v) * v;
    t += m.t_scatter * m.f0 * s;
    const double l = 2.0 * m.radius * (1.0 - 1e-3 * u(rng));
    c.push(v.x(), v.y(), v.z(), fn, t.x(), t.y(), t.z(), l * v.x(), l * v.y(), l * v.z());
  }
  return c;
}

// A symmetric traceless tensor with the given principal values (summing to 0), turned by
// a fixed rotation so that off-diagonal components are exercised too.
inline Mat3 deviator(double a1, double a2, const Mat3& Q) {
  Mat3 d = Mat3::Zero();
  d(0, 0) = a1; d(1, 1) = a2; d(2, 2) = -a1 - a2;
  return Q * d * Q.transpose();
}

inline Mat3 rotation(double ax, double ay, double az, double angle) {
  return Eigen::AngleAxisd(angle, Vec3(ax, ay, az).normalized()).toRotationMatrix();
}

inline Mat3 random_rotation(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0, 1);
  Eigen::Quaterniond q(g(rng), g(rng), g(rng), g(rng));
  return q.normalized().toRotationMatrix();
}

inline ContactSet rotate(const ContactSet& c, const Mat3& Q) {
  ContactSet r;
  r.reserve(c.size());
  for (std::size_t k = 0; k < c.size(); ++k) {
    const Vec3 n = Q * Vec3(c.nx[k], c.ny[k], c.nz[k]);
    const Vec3 t = Q * Vec3(c.tx[k], c.ty[k], c.tz[k]);
    const Vec3 b = Q * Vec3(c.bx[k], c.by[k], c.bz[k]);
    r.push(n.x(), n.y(), n.z(), c.fn[k], t.x(), t.y(), t.z(), b.x(), b.y(), b.z());
  }
  return r;
}

inline double max_abs_diff(const Mat3& a, const Mat3& b) { return (a - b).cwiseAbs().maxCoeff(); }

}  // namespace synth
