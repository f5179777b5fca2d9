// contact/epsd_rolling: kernel and tables. Equations in docs/contact-models.md.
#include "epsd_rolling.hpp"

#include <atomic>
#include <cmath>
#include <limits>
#include <string>

#include "grainlab/contact/pair_materials.hpp"
#include "grainlab/errors.hpp"
#include "grainlab/particles.hpp"

namespace grainlab::contact {

void EpsdRolling::setup(Setup& s) {
  const std::string k = s.params.str("stiffness");
  stiffness = k == "epsd3"         ? RollingStiffness::Epsd3
              : k == "coefficient" ? RollingStiffness::Coefficient
                                   : RollingStiffness::Epsd;
  c_r = s.params.num("c_r");
  if (stiffness == RollingStiffness::Coefficient && !(c_r > 0))
    throw InputError(s.params.pointer() +
                     "/c_r: must be > 0 when stiffness is \"coefficient\" (k_r = c_r k_n R*^2)");
}

std::vector<HistoryDecl> EpsdRolling::history() const {
  return {{"mr_x"}, {"mr_y"}, {"mr_z"}};
}

void EpsdRolling::materials_changed(const Materials& m, const Walls&) {
  const std::size_t n = m.size();
  const double inf = std::numeric_limits<double>::infinity();
  n_mat_ = n;
  pairs_.assign(n * n, {});
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = 0; b < n; ++b) {
      EpsdPair& p = pairs_[a * n + b];
      p.mu_r = pair_coefficient(m, a, b, "mu_r", 0.0, inf);
      p.eta_r = pair_coefficient(m, a, b, "eta_r", 0.0, inf);
      switch (stiffness) {
        case RollingStiffness::Epsd: p.cr = 2.25 * p.mu_r * p.mu_r; break;
        case RollingStiffness::Epsd3:
          p.cr = pair_coefficient(m, a, b, "beta_r", 0.0, inf) * p.mu_r * p.mu_r;
          break;
        case RollingStiffness::Coefficient: p.cr = c_r; break;
      }
    }
}

namespace {

// The kernel with selects instead of branches, so the compiler vectorises it (`omp simd`);
// each lane does the scalar formulas' operations, so results do not depend on the width.
// Returns whether some pair had no normal stiffness (those pairs are left untouched).
template <bool Wall>
[[gnu::always_inline]] inline bool epsd_loop(ContactBatch& b, std::size_t base,
                                             const EpsdPair* __restrict tab) {
  double* __restrict hx = b.history[base].data();
  double* __restrict hy = b.history[base + 1].data();
  double* __restrict hz = b.history[base + 2].data();
  const std::uint32_t *__restrict I = b.i.data(), *__restrict J = b.j.data();
  const std::uint16_t* __restrict pt = b.pair_type.data();
  const double *__restrict nx = b.nx.data(), *__restrict ny = b.ny.data(),
               *__restrict nz = b.nz.data();
  const double *__restrict reff = b.reff.data(), *__restrict ov = b.overlap.data();
  const double *__restrict wx = b.wrx.data(), *__restrict wy = b.wry.data(),
               *__restrict wz = b.wrz.data();
  const double *__restrict fn = b.fn.data(), *__restrict kn = b.kn.data();
  double *__restrict mx = b.mx.data(), *__restrict my = b.my.data(), *__restrict mz = b.mz.data();
  const double* __restrict mass = b.particles->mass.data();
  const double* __restrict rad = b.particles->radius.data();
  const double dt = b.dt;
  // every pair of the batch touches; the engine may call this on slices from several
  // threads at once, so the loop is serial and writes only the batch
  const std::size_t n = b.n;
  int bad = 0;

#pragma omp simd reduction(| : bad)
  for (std::size_t k = 0; k < n; ++k) {
    const double knk = kn[k];
    // kn = 0 at a positive overlap is a configuration error (no normal model before this
    // one), reported by the caller; at overlap exactly 0 (a round-off case of detection)
    // it is legitimate and the pair simply carries no rolling moment
    const bool ok = knk > 0;
    bad |= !ok && ov[k] > 0;
    const EpsdPair& p = tab[pt[k]];
    const double ex = nx[k], ey = ny[k], ez = nz[k];
    const double R = reff[k];
    const double kr = p.cr * knk * R * R;
    // rolling velocity: the twist (along n) removed
    const double wn = wx[k] * ex + wy[k] * ey + wz[k] * ez;
    const double rx = wx[k] - wn * ex, ry = wy[k] - wn * ey, rz = wz[k] - wn * ez;
    // incremental spring moment (LIGGGHTS sign: M on i is minus this), not rotated
    double Mx = hx[k] + kr * dt * rx, My = hy[k] + kr * dt * ry, Mz = hz[k] + kr * dt * rz;
    const double Mmag = std::sqrt(Mx * Mx + My * My + Mz * Mz);
    const double Mmax = p.mu_r * R * std::fabs(fn[k]);
    const bool cap = Mmag > Mmax;  // full mobilisation: on the cap, no dashpot (f = 0)
    const double f = Mmax / (cap ? Mmag : 1.0);  // unconditional: vectorises
    Mx = cap ? Mx * f : Mx; My = cap ? My * f : My; Mz = cap ? Mz * f : Mz;
    hx[k] = ok ? Mx : hx[k]; hy[k] = ok ? My : hy[k]; hz[k] = ok ? Mz : hz[k];
    // below the cap: C_r = 2 eta_r sqrt(I_r k_r), I_r from 1/I_r = sum 1/(1.4 m R^2)
    const std::uint32_t i = I[k];
    const double ai = 1.4 * mass[i] * rad[i] * rad[i];
    double Ir = ai;
    if constexpr (!Wall) {
      const std::uint32_t j = J[k];
      const double aj = 1.4 * mass[j] * rad[j] * rad[j];
      Ir = ai * aj / (ai + aj);
    }
    const double cr = 2.0 * p.eta_r * std::sqrt(Ir * (kr > 0 ? kr : 0.0));
    Mx = cap ? Mx : Mx + cr * rx; My = cap ? My : My + cr * ry; Mz = cap ? Mz : Mz + cr * rz;
    mx[k] = ok ? mx[k] - Mx : mx[k]; my[k] = ok ? my[k] - My : my[k];
    mz[k] = ok ? mz[k] - Mz : mz[k];
  }
  return bad != 0;
}

// the loop compiled at each vector level (grainlab/simd.hpp)
template <bool Wall>
GRAINLAB_TARGET_AVX512 bool epsd_avx512(ContactBatch& b, std::size_t base, const EpsdPair* tab) {
  return epsd_loop<Wall>(b, base, tab);
}
template <bool Wall>
GRAINLAB_TARGET_AVX2 bool epsd_avx2(ContactBatch& b, std::size_t base, const EpsdPair* tab) {
  return epsd_loop<Wall>(b, base, tab);
}
template <bool Wall>
bool epsd_kernel(SimdLevel level, ContactBatch& b, std::size_t base, const EpsdPair* tab) {
  switch (level) {
    case SimdLevel::avx512: return epsd_avx512<Wall>(b, base, tab);
    case SimdLevel::avx2: return epsd_avx2<Wall>(b, base, tab);
    default: return epsd_loop<Wall>(b, base, tab);
  }
}

}  // namespace

void EpsdRolling::compute(ContactBatch& b, std::size_t base) {
  if (b.n == 0) return;
  if (b.n_materials != n_mat_)
    throw RunError("contact/epsd_rolling: batch has " + std::to_string(b.n_materials) +
                   " materials, the model's tables " + std::to_string(n_mat_));
  if (!b.particles) throw RunError("contact/epsd_rolling: the batch carries no particles");
  const bool bad = b.wall ? epsd_kernel<true>(simd, b, base, pairs_.data())
                          : epsd_kernel<false>(simd, b, base, pairs_.data());
  if (!bad) return;
  std::size_t k = 0;
  while (k < b.n && (b.kn[k] > 0 || !(b.overlap[k] > 0))) ++k;
  throw RunError(std::string("contact/epsd_rolling: touching ") +
                 (b.wall ? "particle-wall" : "particle-particle") + " contact of particle id " +
                 std::to_string(b.particles->id[b.i[k]]) +
                 " has normal stiffness kn = 0: the rolling model needs a normal contact "
                 "model (e.g. contact/hertz_mindlin) before it in the stage's components");
}

}  // namespace grainlab::contact
