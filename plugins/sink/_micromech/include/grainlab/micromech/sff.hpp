#pragma once
// The stress-force-fabric relation (Eq. 40, Chantawarangul 1993):
//
//   sigma_ij = (m_v f0 l0 / 3) [ delta_ij + (2/5)(a^r_ij + a^n_ij + (3/2) a^t_ij)
//              + (2/35) { (a^n_kl - a^t_kl) a^r_kl delta_ij + (4 a^n_il + 3 a^t_il) a^r_lj } ]
//
// Its trace gives p = m_v f0 l0 (1 + (2/15) a^n:a^r) / 3, while Love-Weber over the same
// particle pairs gives p = (1/3V) sum_c fn^c |b^c|. They agree (for fn uncorrelated with
// |b|, as in an isotropic packing of equal spheres) only with the pairing
//   m_v = 2 N_c / V   ("twice the number of contacts over the volume": both sides)
//   l0  = mean contact-vector length |l| over both sides of every contact = mean |b| / 2
// i.e. m_v l0 = (N_c / V) mean |b|. The other reading (m_v = 2 N_c / V with l0 the branch
// length) doubles the stress; the isotropic test in tests/micromech pins this down.
#include "grainlab/micromech/contact_set.hpp"
#include "grainlab/micromech/tensors.hpp"

namespace grainlab::micromech {

struct SffScale {
  double m_v = 0;  // 2 N_c / V
  double l0 = 0;   // mean |b| / 2
};
// From the particle-pair contacts (wall contacts have no second particle: leave them out).
SffScale sff_scale(const ContactSet& pairs, double volume);

Mat3 sff_stress(const SffScale& s, double f0, const Mat3& a_r, const Mat3& a_n, const Mat3& a_t);

}  // namespace grainlab::micromech
