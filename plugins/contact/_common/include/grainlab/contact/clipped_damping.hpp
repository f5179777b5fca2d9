#pragma once
// Damping calibrated for a normal force clipped at zero (limit_force), so that an impact
// rebounds at exactly the input restitution e while |F_t| <= mu_s F_n can hold too.
//
// With the force clipped, the contact ends when k d + gamma v_n first reaches 0, before the
// overlap closes, so the usual damping (beta = ln e / sqrt(ln^2 e + pi^2), exact when the
// force may turn attractive) loses too little energy: e = 0.5 rebounds at 0.550 with Hertz.
// Both models' clipped impacts are scale-free (the rebound ratio depends on the damping
// ratio only), so one damping per e is solved here, once per pair table:
//  - linear spring-dashpot: in closed form. With zeta = gamma / (2 sqrt(k m)) and the
//    contact's end where k x + gamma x' = 0, e = exp(-zeta w0 t_c), w0 t_c =
//    (pi - 2 atan(zeta / s)) / s with s = sqrt(1 - zeta^2) (underdamped), 2 (critical),
//    ln((zeta + s) / (zeta - s)) / s with s = sqrt(zeta^2 - 1) (overdamped) -- Schwager and
//    Poeschel's result (Granular Matter 9, 2007), rederived in docs/contact-models.md;
//  - Hertz: x'' = -(x^1.5 + c x^0.25 x'), c = sqrt(5) |beta| (the hertz_mindlin damping in
//    units of the impact speed and the maximal overlap), integrated with RK4.
// e = 1 needs no damping; e = 0 is out of reach (e -> 0 only as the damping -> infinity).
#include <cmath>
#include <numbers>
#include <string>

#include "grainlab/errors.hpp"
#include "grainlab/number_text.hpp"
#include "grainlab/params.hpp"

namespace grainlab::contact {

// Rebound ratio of a linear spring-dashpot impact with damping ratio zeta >= 0, force
// clipped at zero.
inline double linear_clipped_restitution(double zeta) {
  if (zeta <= 0) return 1.0;
  double w0tc;
  if (zeta < 1) {
    const double s = std::sqrt(1 - zeta * zeta);
    w0tc = (std::numbers::pi - 2 * std::atan(zeta / s)) / s;
  } else if (zeta == 1) {
    w0tc = 2;
  } else {
    const double s = std::sqrt(zeta * zeta - 1);
    w0tc = std::log((zeta + s) / (zeta - s)) / s;
  }
  return std::exp(-zeta * w0tc);
}

// Rebound ratio of the nondimensional clipped Hertz impact with the hertz_mindlin damping
// beta (<= 0): RK4 at step h (the contact lasts about 3.2; the default's error is below
// 1e-7, tests/contact/test_restitution.cpp halves it to check).
inline double hertz_clipped_restitution(double beta, double h = 1e-4) {
  const double c = std::sqrt(5.0) * -beta;
  auto force = [c](double x, double u) {
    if (x <= 0) return 0.0;
    const double r = std::sqrt(x);
    const double F = x * r + c * std::sqrt(r) * u;
    return F < 0 ? 0.0 : F;
  };
  double x = 0, u = 1;
  for (long k = 0; k < 50'000'000; ++k) {
    const double a1 = -force(x, u);
    const double a2 = -force(x + 0.5 * h * u, u + 0.5 * h * a1);
    const double a3 = -force(x + 0.5 * h * (u + 0.5 * h * a1), u + 0.5 * h * a2);
    const double a4 = -force(x + h * (u + 0.5 * h * a2), u + h * a3);
    x += h * (u + h / 6 * (a1 + a2 + a3));
    u += h / 6 * (a1 + 2 * a2 + 2 * a3 + a4);
    // over once separating with the clipped force gone (or the overlap closed)
    if (u < 0 && (x <= 0 || force(x, u) == 0)) return -u;
  }
  throw RunError("hertz_clipped_restitution: the impact did not end (damping beta = " +
                 number_text(beta) + ")");
}

// The damping that makes `rebound(d)` equal e, by bisection on d in [0, inf): rebound
// falls from 1 at d = 0 towards 0.
template <class Rebound>
double solve_clipped_damping(double e, Rebound rebound, const std::string& where) {
  if (!(e > 0 && e <= 1))
    throw InputError(where + ": restitution " + number_text(e) +
                     " cannot be reached with the force clipped at 0 (e -> 0 only as the damping "
                     "-> infinity); use damping_calibration: \"unclipped\" with limit_force: false for e = 0");
  if (e == 1) return 0.0;
  double lo = 0, hi = 1;
  while (rebound(hi) > e) {
    lo = hi;
    hi *= 2;
    if (hi > 1e6)
      throw InputError(where + ": restitution " + number_text(e) +
                       " is too small for the clipped calibration (the damping would exceed 1e6)");
  }
  for (int it = 0; it < 60 && hi - lo > 1e-12 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    (rebound(mid) > e ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// A model's damping_calibration parameter: true for "clipped", which needs limit_force.
inline bool read_clipped_calibration(const Params& p, bool limit_force) {
  const bool clipped = p.str("damping_calibration") == "clipped";
  if (clipped && !limit_force)
    throw InputError(p.pointer() +
                     "/damping_calibration: \"clipped\" solves the damping for a normal force clipped at 0; "
                     "set limit_force: true as well (or use \"unclipped\")");
  return clipped;
}

// beta (<= 0, hertz_mindlin's convention) for which the clipped Hertz impact rebounds at e.
inline double hertz_clipped_beta(double e, const std::string& where) {
  return -solve_clipped_damping(e, [](double b) { return hertz_clipped_restitution(-b); }, where);
}

// The damping ratio zeta (>= 0) for which the clipped linear impact rebounds at e.
inline double linear_clipped_zeta(double e, const std::string& where) {
  return solve_clipped_damping(e, linear_clipped_restitution, where);
}

}  // namespace grainlab::contact
