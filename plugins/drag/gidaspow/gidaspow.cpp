// drag/gidaspow: the batch kernel, its input checks and the parameter checks.
#include "gidaspow.hpp"

#include <cstddef>
#include <sstream>
#include <string>

#include "grainlab/errors.hpp"

namespace grainlab::drag {

namespace {

// One item's inputs are physical: a_f in (0,1], d_p > 0, slip >= 0, all finite
// (written negated so NaN fails too).
inline bool item_ok(double a, double d, double s) {
  return a > 0.0 && a <= 1.0 && d > 0.0 && std::isfinite(d) && s >= 0.0 && std::isfinite(s);
}

[[noreturn]] void throw_bad_item(const DragInput& in, std::size_t k) {
  std::ostringstream m;
  m.precision(17);
  m << "drag/gidaspow: item " << k << ": ";
  const double a = in.a_f[k], d = in.d_p[k], s = in.slip[k];
  if (!(a > 0.0 && a <= 1.0))
    m << "fluid fraction a_f = " << a << " is outside (0, 1]";
  else if (!(d > 0.0 && std::isfinite(d)))
    m << "particle diameter d_p = " << d << " must be finite and > 0";
  else
    m << "slip speed |u_f - v_p| = " << s << " must be finite and >= 0";
  throw RunError(m.str());
}

// Whole-array loop; the blend is a template argument so the loop body has no mode branch.
// Exceptions may not leave an OpenMP region: the first bad index is reduced and thrown after.
template <bool Smooth>
std::size_t run(const DragInput& in, std::span<double> out, double a_s) {
  const std::size_t n = out.size();
  const double rho = in.rho_f, mu = in.mu_f;
  const double* a_f = in.a_f.data();
  const double* d_p = in.d_p.data();
  const double* slip = in.slip.data();
  double* beta = out.data();
  std::size_t bad = n;
#pragma omp parallel for schedule(static) reduction(min : bad)
  for (std::size_t k = 0; k < n; ++k) {
    const double a = a_f[k], d = d_p[k], s = slip[k];
    if (!item_ok(a, d, s)) {
      bad = k < bad ? k : bad;
      beta[k] = 0.0;
      continue;
    }
    if constexpr (Smooth) {
      const double phi = huilin_phi(a, a_s);
      beta[k] = (1.0 - phi) * beta_ergun(a, d, s, rho, mu) + phi * beta_wen_yu(a, d, s, rho, mu);
    } else {
      beta[k] = a <= a_s ? beta_ergun(a, d, s, rho, mu) : beta_wen_yu(a, d, s, rho, mu);
    }
  }
  return bad;
}

}  // namespace

void Gidaspow::setup(Setup& s) {
  switch_fraction = s.params.num("switch_fraction");
  // The declaration bounds it to (0, 1]; a_f = 1 is pure fluid, so 1 would make Wen-Yu
  // unreachable -- the open range (0, 1) is checked here.
  if (!(switch_fraction > 0.0 && switch_fraction < 1.0))
    throw InputError(s.params.pointer() + "/switch_fraction: " + std::to_string(switch_fraction) +
                     " is outside (0, 1); give the fluid fraction where Ergun hands over to "
                     "Wen-Yu (Gidaspow: 0.8)");
  smooth = s.params.str("blend") == "smooth";
}

void Gidaspow::beta(const DragInput& in, std::span<double> out) const {
  const std::size_t n = out.size();
  if (in.a_f.size() != n || in.d_p.size() != n || in.slip.size() != n)
    throw RunError("drag/gidaspow: array sizes differ (a_f " + std::to_string(in.a_f.size()) +
                   ", d_p " + std::to_string(in.d_p.size()) + ", slip " +
                   std::to_string(in.slip.size()) + ", beta " + std::to_string(n) + ")");
  if (!(in.rho_f > 0.0 && std::isfinite(in.rho_f)) || !(in.mu_f > 0.0 && std::isfinite(in.mu_f)))
    throw RunError("drag/gidaspow: fluid density rho_f = " + std::to_string(in.rho_f) +
                   " and viscosity mu_f = " + std::to_string(in.mu_f) + " must be finite and > 0");
  const std::size_t bad = smooth ? run<true>(in, out, switch_fraction)
                                 : run<false>(in, out, switch_fraction);
  if (bad < n) throw_bad_item(in, bad);
}

}  // namespace grainlab::drag
