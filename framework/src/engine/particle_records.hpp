#pragma once
// The force pass's particle records (force_pass.cpp), packed from the particle columns at
// the CPU's vector level (grainlab/simd.hpp): xr, x, y, z, r per particle, which the
// contact test reads and the contact geometry reads again, and pk, vx, vy, vz, m, wx, wy,
// wz and a zero per particle, for the contact geometry (pair_geometry.hpp). Copies only:
// every level writes the same bits.
#include <cstddef>

#include "grainlab/particles.hpp"
#include "grainlab/simd.hpp"

namespace grainlab::detail {

// Particles [a0, a1).
using PackParticles = void (*)(const Particles& P, double* xr, double* pk, std::size_t a0,
                               std::size_t a1);

// The widest version for `level`: four particles at a time from AVX2 on (the columns
// transposed in registers), else the scalar loop.
PackParticles pack_particles_for(SimdLevel level);

}  // namespace grainlab::detail
