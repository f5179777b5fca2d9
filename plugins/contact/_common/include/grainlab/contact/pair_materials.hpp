#pragma once
// Pair properties shared by the contact plugins (header only; each plugin is its own .so).
// The equivalent moduli of the paper's section 2.1 (docs/paper.md): 1/E* = sum (1-nu^2)/E,
// 1/G* = sum 2(2-nu)(1+nu)/E; a rigid material (walls) adds nothing to either sum. The pair
// value of restitution, mu_s, mu_r, eta_r, beta_r is the one /material_pairs gives for the
// two materials, else (a project convention) the geometric mean of both materials'.
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "grainlab/errors.hpp"
#include "grainlab/number_text.hpp"
#include "grainlab/state.hpp"

namespace grainlab::contact {

// Elastic constants of one material, checked (a clear error naming the JSON pointer).
struct Elastic {
  double E = 0, nu = 0;
};

inline std::string material_pointer(const Materials& m, std::size_t k, const char* key) {
  return "/materials/" + m.names[k] + "/" + key;
}

// A rigid material: E = +inf, nu = 0, so (1 - nu^2)/E and 2(2 - nu)(1 + nu)/E are exactly 0
// and E*, G* are the other material's alone (the limit of a huge E, without its round-off).
inline Elastic read_elastic(const Materials& m, std::size_t k) {
  if (m.rigid(k)) return {std::numeric_limits<double>::infinity(), 0.0};
  Elastic el{m.get(k, "E"), m.get(k, "nu")};
  if (!(el.E > 0))
    throw InputError(material_pointer(m, k, "E") + ": Young's modulus must be > 0 Pa");
  if (!(el.nu > -1 && el.nu < 0.5))
    throw InputError(material_pointer(m, k, "nu") + ": Poisson's ratio must lie in (-1, 0.5)");
  return el;
}

// A property with bounds [lo, hi] (hi may be +inf); lo_open makes lo exclusive.
inline double read_bounded(const Materials& m, std::size_t k, const char* key, double lo,
                           double hi, bool lo_open = false) {
  const double v = m.get(k, key);
  const bool ok = (lo_open ? v > lo : v >= lo) && v <= hi;
  if (!ok) {
    std::string range = std::string(lo_open ? "(" : "[") + number_text(lo) + ", " +
                        (std::isinf(hi) ? std::string("inf)") : number_text(hi) + "]");
    throw InputError(material_pointer(m, k, key) + ": " + number_text(v) + " is outside " + range);
  }
  return v;
}

// The pair value of coefficient `key` in [lo, hi] for materials a and b: /material_pairs'
// value if one is given (checked against the same range, its pointer named), else the
// geometric mean of both materials' values (each checked).
inline double pair_coefficient(const Materials& m, std::size_t a, std::size_t b, const char* key,
                               double lo, double hi) {
  if (const MaterialPair* p = m.pair_setting(a, b, key)) {
    const json& v = p->props.at(key);
    const std::string ptr = p->pointer + "/" + key;
    if (!v.is_number()) throw InputError(ptr + ": expected a number");
    const double x = v.get<double>();
    if (!(x >= lo && x <= hi))
      throw InputError(ptr + ": " + number_text(x) + " is outside [" + number_text(lo) + ", " +
                       (std::isinf(hi) ? std::string("inf)") : number_text(hi) + "]"));
    return x;
  }
  return std::sqrt(read_bounded(m, a, key, lo, hi) * read_bounded(m, b, key, lo, hi));
}

inline double e_star(const Elastic& a, const Elastic& b) {
  return 1.0 / ((1 - a.nu * a.nu) / a.E + (1 - b.nu * b.nu) / b.E);
}
inline double g_star(const Elastic& a, const Elastic& b) {
  return 1.0 / (2 * (2 - a.nu) * (1 + a.nu) / a.E + 2 * (2 - b.nu) * (1 + b.nu) / b.E);
}
inline double geometric_mean(double a, double b) { return std::sqrt(a * b); }

// beta = ln e / sqrt(ln^2 e + pi^2) (<= 0; 0 for e = 1).
// ln e / sqrt(ln^2 e + pi^2); at e = 0 its limit, -1 (ln e -> -infinity): the critically
// damped linear oscillator, the perfectly plastic end of the range.
inline double restitution_beta(double e) {
  if (e == 0) return -1.0;
  const double le = std::log(e);
  return le / std::sqrt(le * le + std::numbers::pi * std::numbers::pi);
}

// The pair's restitution, in its physical range [0, 1] (0 through restitution_beta's limit).
inline double pair_restitution(const Materials& m, std::size_t a, std::size_t b) {
  return pair_coefficient(m, a, b, "restitution", 0.0, 1.0);
}
inline double pair_friction(const Materials& m, std::size_t a, std::size_t b) {
  return pair_coefficient(m, a, b, "mu_s", 0.0, std::numeric_limits<double>::infinity());
}

}  // namespace grainlab::contact
