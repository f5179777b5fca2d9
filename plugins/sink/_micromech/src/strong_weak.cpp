#include "grainlab/micromech/strong_weak.hpp"

#include "grainlab/micromech/anisotropy.hpp"

namespace grainlab::micromech {

StrongWeak strong_weak(const ContactSet& c, double threshold) {
  StrongWeak r;
  const std::size_t n = c.size();
  if (n == 0) return r;
  double sum = 0;
  for (double f : c.fn) sum += f;
  r.mean_fn = sum / double(n);
  const double cut = threshold * r.mean_fn;
  double Rs[3][3] = {}, Rw[3][3] = {}, fs = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double v[3] = {c.nx[k], c.ny[k], c.nz[k]};
    const bool strong = c.fn[k] >= cut;
    auto& R = strong ? Rs : Rw;
    (strong ? r.strong : r.weak).contacts++;
    if (strong) fs += c.fn[k];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) R[i][j] += v[i] * v[j];
  }
  r.strong_force_share = sum != 0 ? fs / sum : 0.0;
  auto finish = [](Network& net, double (&R)[3][3]) {
    if (net.contacts == 0) return;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) net.R(i, j) = R[i][j] / double(net.contacts);
    net.ar = fabric_anisotropy(net.R);
  };
  finish(r.strong, Rs);
  finish(r.weak, Rw);
  return r;
}

}  // namespace grainlab::micromech
