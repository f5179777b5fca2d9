#pragma once
// Quasi-static measures: the unbalanced force index (the paper's Eq. 24), the inertial number
// and the grain scale they use.
#include "grainlab/state.hpp"

namespace grainlab::cell_test {

// I_uf = sqrt(mean_p |f_res,p|^2) / sqrt(mean_c |f_c|^2) over particles and touching
// contacts (particle pairs and wall contacts). f_res is the particles' total force of the
// last step (s.particles.fx..). No contact: 1 (no load path, not quasi-static).
double unbalanced_force_index(const SimState& s);

// d50 by mass (the sieve d50 of the PSD), m.
double mass_median_diameter(const Particles& p);
// Mean grain density, kg/m^3 (total mass / total solid volume).
double grain_density(const Particles& p);

// I = rate d50 sqrt(rho / p')  and its inverse.
double inertial_number(double rate, double d50, double rho, double p_eff);
double rate_for_inertial_number(double I, double d50, double rho, double p_eff);

}  // namespace grainlab::cell_test
