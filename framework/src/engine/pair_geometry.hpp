#pragma once
// The force pass's contact geometry (force_pass.cpp): each touching particle pair's
// particles and type, overlap, normal, effective radius and mass, relative velocity at
// the contact point and relative spin, written into the contact set with its outputs
// zeroed and its history's source noted, at the CPU's vector level (grainlab/simd.hpp).
// Every level writes the same bits: each lane does the scalar loop's operations in the
// scalar loop's order (no FMA).
#include <cstdint>

#include "contact_set.hpp"
#include "grainlab/simd.hpp"

namespace grainlab::detail {

struct PairSources {
  const double* xr;  // x, y, z, r per particle
  const double* pk;  // vx, vy, vz, m, wx, wy, wz, (unused) per particle
  const std::uint32_t *ci, *cj;  // the candidates' particles
  const std::uint16_t* type;     // and pair types
  std::uint32_t* slot;           // per candidate: becomes 1 + its contact's place
  const std::uint32_t* touch;    // touch[q]: contact q's candidate
  std::uint32_t* src;            // per contact: 1 + its place in the last pass (its old slot)
};

// Contacts [q0, q1) of `set`. Returns the largest overlap / min(r_i, r_j) among them, or
// 0 (the overlap guard's measure).
using PairGeometry = double (*)(const PairSources& in, ContactSet& set, std::uint32_t q0,
                                std::uint32_t q1);

// The widest version for `level`: four contacts at a time from AVX2 on, else the scalar
// loop.
PairGeometry pair_geometry_for(SimdLevel level);

}  // namespace grainlab::detail
