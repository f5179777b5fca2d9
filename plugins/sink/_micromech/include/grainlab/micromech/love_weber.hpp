#pragma once
// Love-Weber average stress (Eq. 39), compression positive.
//
//   sigma_ij = -(1/V) sum_p sum_{c in p} f_i^c l_j^c     (l: contact point - centre of p)
//
// Summed once per contact this is (1/V) sum_c f_i^c b_j^c: for a particle pair the two sides
// combine to b = x_i - x_j (f on i from j); for a wall contact only the particle side
// exists and b = x_i - (contact point) = -l. ContactSet stores exactly these b, so particle
// pairs and wall contacts go through the same sum (append the wall set to the pair set).
// In static equilibrium, with the wall contacts included, this equals the boundary
// (wall) stress exactly; without them it misses the boundary layer's share.
#include "grainlab/micromech/contact_set.hpp"
#include "grainlab/micromech/tensors.hpp"

namespace grainlab::micromech {

// The full (not symmetrised) tensor (1/V) sum_c (fn n + t) (x) b. Out of equilibrium it has
// a small antisymmetric part; invariants() uses the symmetric part.
Mat3 love_weber(const ContactSet& c, double volume);

}  // namespace grainlab::micromech
