#pragma once
// Fabric (Eq. 28) and the direct (bin-free) estimates of the contact-force anisotropy
// tensors (Eqs. 29-35 without bins). The binned estimates are in sphere_bins.hpp.
//
// Second-order model (Rothenburg & Bathurst 1989):
//   E(n)    = (1/4 pi)(1 + a^r_ij n_i n_j)                        contact-normal density
//   fn(n)   = f0 (1 + a^n_ij n_i n_j)                             mean normal force
//   ft_i(n) = f0 (a^t_ij n_j - (a^t_kl n_k n_l) n_i)              mean tangential force
//
// Direct estimates (Ouadfel & Rothenburg 2001; also Guo & Zhao 2013): a sum over contacts
// samples the sphere with density E, so the surface integral (1/4 pi) int g dOmega equals
// (1/N_c) sum_c g(n^c) / (1 + a^r:n^c n^c). Hence, with w_c = 1/(1 + a^r:n^c n^c):
//   f0     = (1/N_c) sum w_c fn^c
//   F^n_ij = (1/N_c) sum w_c fn^c n_i n_j,     a^n = 7.5 (F^n - f0 I/3) / f0
//   F^t_ij = (1/N_c) sum w_c t_i^c n_j,        a^t = 5 sym(F^t) / f0
// These are exact in expectation for the second-order model (the binned ones carry a small
// bin-discretisation error). Where 1 + a^r:nn falls below kMinDensityFactor (a^r so strong
// that the second-order density turns negative there) it is floored; the count is reported.
#include <cstddef>

#include "grainlab/micromech/contact_set.hpp"
#include "grainlab/micromech/tensors.hpp"

namespace grainlab::micromech {

inline constexpr double kMinDensityFactor = 0.05;

// R_ij = (1/N_c) sum n_i n_j (zero tensor for an empty set).
Mat3 fabric_tensor(const ContactSet& c);
// a^r_ij = 7.5 (R_ij - delta_ij / 3).
Mat3 fabric_anisotropy(const Mat3& R);

struct ForceAnisotropy {
  double f0 = 0;                 // mean normal force over the sphere (Eq. 30)
  Mat3 Fn = Mat3::Zero();        // average normal force tensor (Eq. 31)
  Mat3 an = Mat3::Zero();        // normal force anisotropy (Eq. 32)
  Mat3 Ft = Mat3::Zero();        // average tangential force tensor (Eq. 34), unsymmetrised
  Mat3 at = Mat3::Zero();        // tangential force anisotropy (Eq. 35), symmetric part
  std::size_t floored = 0;       // direct: contacts whose density factor was floored
  std::size_t empty_bins = 0;    // binned: bins without contacts
};

// From f0, F^n, F^t: a^n = 7.5 (F^n - f0 I/3)/f0, a^t = 5 sym(F^t)/f0 (zero if f0 <= 0).
void finish_force_anisotropy(ForceAnisotropy& a);

ForceAnisotropy direct_force_anisotropy(const ContactSet& c, const Mat3& a_r);

}  // namespace grainlab::micromech
