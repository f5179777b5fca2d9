#pragma once
// Strong and weak contact networks (Thornton & Antony 1998; Radjai et al. 1998): a contact
// is strong when fn >= threshold * mean fn (threshold 1 in the paper), weak otherwise.
#include <cstddef>

#include "grainlab/micromech/contact_set.hpp"
#include "grainlab/micromech/tensors.hpp"

namespace grainlab::micromech {

struct Network {
  std::size_t contacts = 0;
  Mat3 R = Mat3::Zero();   // fabric tensor of the subset (Eq. 28); zero if empty
  Mat3 ar = Mat3::Zero();  // its anisotropy 7.5 (R - I/3); zero if empty
};

struct StrongWeak {
  double mean_fn = 0;
  double strong_force_share = 0;  // sum of fn over strong contacts / sum over all
  Network strong, weak;
};

StrongWeak strong_weak(const ContactSet& c, double threshold = 1.0);

}  // namespace grainlab::micromech
