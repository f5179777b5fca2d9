#pragma once
// The per-particle loops of a step at the CPU's vector level (grainlab/simd.hpp): the
// half kick (v += dt/2 a: the one expression of half_kick, the first half of
// kick_and_drift and the fused force pass, so all give the same bits), the first half
// kick with the drift, and the health scan's finiteness test. Each particle's arithmetic
// is the same at every level, so every level gives the same bits.
#include <cstddef>

#include "grainlab/particles.hpp"
#include "grainlab/simd.hpp"

namespace grainlab::detail {

struct ParticleSteps {
  // v += h a, w += h alpha for particles [a0, a1)
  void (*half_kick)(Particles& P, std::size_t a0, std::size_t a1, double h);
  // the half kick, then x += dt v; returns the largest squared displacement from (x0, y0,
  // z0) (NaN displacements ignored, as std::max(worst, d) ignores them)
  double (*kick_drift)(Particles& P, const double* x0, const double* y0, const double* z0,
                       std::size_t a0, std::size_t a1, double dt, double h);
  // the half kick, as half_kick; returns the largest |v + h a|^2 after it over [a0, a1):
  // the speed the next step's first half kick gives while nothing changes the particles
  // or their loads (a NaN ignored: the health scan stops such a step)
  double (*half_kick_next_speed)(Particles& P, std::size_t a0, std::size_t a1, double h);
  // 1 if a particle of [a0, a1) has a non-finite position, velocity, force or spin: the
  // sum of the twelve, in that order, is not finite
  int (*non_finite)(const Particles& P, std::size_t a0, std::size_t a1);
};

ParticleSteps particle_steps_for(SimdLevel level);

}  // namespace grainlab::detail
