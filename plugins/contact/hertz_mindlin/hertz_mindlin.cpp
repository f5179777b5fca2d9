// contact/hertz_mindlin: the kernel and its tables. See hertz_mindlin.hpp and
// docs/contact-models.md for the equations and the LIGGGHTS correspondence.
#include "hertz_mindlin.hpp"

#include <algorithm>
#include <sstream>
#include <iomanip>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "grainlab/errors.hpp"
#include "grainlab/contact/clipped_damping.hpp"
#include "grainlab/contact/pair_materials.hpp"

namespace grainlab::contact {

void HertzMindlin::setup(Setup& s) {
  limit_force = s.params.flag("limit_force");
  tangential_damping = s.params.flag("tangential_damping");
  rescale_history = s.params.str("history_rotation") == "project_rescale";
  impact_speed_floor = s.params.num("impact_speed_floor");
  coulomb_on_total = s.params.str("coulomb_cap") == "total";
  clipped_calibration = read_clipped_calibration(s.params, limit_force);
}

// beta for a pair's restitution: LIGGGHTS' formula (exact while the force may turn
// attractive) or, with the clipped calibration, the damping whose clipped impact rebounds
// at e (clipped_damping.hpp; solved once per value of e, kept).
double HertzMindlin::damping_beta(double e, const std::string& where) {
  if (!clipped_calibration) return restitution_beta(e);
  auto it = clipped_beta_.find(e);
  if (it == clipped_beta_.end()) it = clipped_beta_.emplace(e, hertz_clipped_beta(e, where)).first;
  return it->second;
}

std::vector<HistoryDecl> HertzMindlin::history() const {
  return {{"dt_x"}, {"dt_y"}, {"dt_z"}};
}

void HertzMindlin::materials_changed(const Materials& m, const Walls&) {
  const std::size_t n = m.size();
  std::vector<Elastic> el(n);
  for (std::size_t a = 0; a < n; ++a) el[a] = read_elastic(m, a);
  const double c = -2.0 * std::sqrt(5.0 / 6.0);
  n_mat_ = n;
  pairs_.assign(n * n, {});
  estar_.assign(n * n, 0);
  E_.resize(n);
  nu_.resize(n);
  for (std::size_t a = 0; a < n; ++a) {
    E_[a] = el[a].E;
    nu_[a] = el[a].nu;
    for (std::size_t b = 0; b < n; ++b) {
      const double Es = e_star(el[a], el[b]), Gs = g_star(el[a], el[b]);
      const double beta = damping_beta(pair_restitution(m, a, b),
                                       "materials " + m.names[a] + " and " + m.names[b]);
      HertzPair& p = pairs_[a * n + b];
      p.kn_coef = 4.0 / 3.0 * Es;
      p.kt_coef = 8.0 * Gs;
      p.gn_coef = c * beta * std::sqrt(2.0 * Es);
      p.gt_coef = tangential_damping ? c * beta * std::sqrt(8.0 * Gs) : 0.0;
      p.mu_s = pair_friction(m, a, b);
      estar_[a * n + b] = Es;
    }
  }
}

namespace {

// The kernel, one instance per combination of the loop-invariant options, written with
// selects instead of branches so the compiler vectorises it (`omp simd`); every lane does
// the same operations as the scalar formulas, so results do not depend on the vector width.
template <bool Limit, bool Rescale, bool CapTotal>
[[gnu::always_inline]] inline void hertz_loop(ContactBatch& b, std::size_t base,
                                              const HertzPair* __restrict tab) {
  double* __restrict hx = b.history[base].data();
  double* __restrict hy = b.history[base + 1].data();
  double* __restrict hz = b.history[base + 2].data();
  const std::uint16_t* __restrict pt = b.pair_type.data();
  const double *__restrict nx = b.nx.data(), *__restrict ny = b.ny.data(),
               *__restrict nz = b.nz.data();
  const double *__restrict ov = b.overlap.data(), *__restrict reff = b.reff.data(),
               *__restrict meff = b.meff.data();
  const double *__restrict vx = b.vx.data(), *__restrict vy = b.vy.data(),
               *__restrict vz = b.vz.data();
  double *__restrict fn = b.fn.data(), *__restrict ftx = b.ftx.data(),
         *__restrict fty = b.fty.data(), *__restrict ftz = b.ftz.data();
  double* __restrict kno = b.kn.data();
  const double dt = b.dt;
  // every pair of the batch touches; the engine may call this on slices from several
  // threads at once, so the loop is serial and writes only the batch
  const std::size_t n = b.n;

#pragma omp simd
  for (std::size_t k = 0; k < n; ++k) {
    const double d = ov[k];
    const HertzPair& p = tab[pt[k]];
    const double ex = nx[k], ey = ny[k], ez = nz[k];
    const double sq = std::sqrt(reff[k] * d);
    const double damp = std::sqrt(sq * meff[k]);
    const double knk = p.kn_coef * sq, ktk = p.kt_coef * sq;
    const double gn = p.gn_coef * damp, gt = p.gt_coef * damp;

    const double vn = vx[k] * ex + vy[k] * ey + vz[k] * ez;
    double Fn = knk * d - gn * vn;
    if constexpr (Limit) Fn = Fn < 0 ? 0.0 : Fn;
    fn[k] += Fn;
    kno[k] = knk;

    const double vtx = vx[k] - vn * ex, vty = vy[k] - vn * ey, vtz = vz[k] - vn * ez;
    double sx = hx[k], sy = hy[k], sz = hz[k];
    if constexpr (Rescale) {
      // rotate the old spring into the current tangent plane keeping its length, then add
      const double s2 = sx * sx + sy * sy + sz * sz;
      const double r = sx * ex + sy * ey + sz * ez;
      sx -= r * ex; sy -= r * ey; sz -= r * ez;
      const double p2 = sx * sx + sy * sy + sz * sz;
      const double f = p2 > 0 ? std::sqrt(s2 / (p2 > 0 ? p2 : 1.0)) : 1.0;  // no 0/0
      sx *= f; sy *= f; sz *= f;
      sx += vtx * dt; sy += vty * dt; sz += vtz * dt;
    } else {
      // LIGGGHTS: add the increment, then remove the normal component
      sx += vtx * dt; sy += vty * dt; sz += vtz * dt;
      const double r = sx * ex + sy * ey + sz * ez;
      sx -= r * ex; sy -= r * ey; sz -= r * ez;
    }
    double Ftx = -ktk * sx, Fty = -ktk * sy, Ftz = -ktk * sz;
    const double Ffric = p.mu_s * std::fabs(Fn);
    if constexpr (CapTotal) {
      // Coulomb on spring + dashpot: above mu |F_n| the force sits on the limit along the
      // trial direction, and the spring is truncated to carry it alone (as LIGGGHTS does
      // for the spring force), so |F_t| <= mu_s |F_n| always
      Ftx -= gt * vtx; Fty -= gt * vty; Ftz -= gt * vtz;
      const double F = std::sqrt(Ftx * Ftx + Fty * Fty + Ftz * Ftz);
      // divisions are done for every lane (unconditional code vectorises), used if sliding
      const bool slide = F > Ffric;
      const double ratio = Ffric / (slide ? F : 1.0);
      Ftx = slide ? Ftx * ratio : Ftx; Fty = slide ? Fty * ratio : Fty;
      Ftz = slide ? Ftz * ratio : Ftz;
      const double tx = -Ftx / ktk, ty = -Fty / ktk, tz = -Ftz / ktk;
      sx = slide ? tx : sx; sy = slide ? ty : sy; sz = slide ? tz : sz;
    } else {
      // sliding (the spring force above the limit, so |s| > 0): on the Coulomb limit,
      // spring truncated, no damping; sticking: spring + dashpot
      const double smag = std::sqrt(sx * sx + sy * sy + sz * sz);
      const double Fel = ktk * smag;
      // divisions are done for every lane (unconditional code vectorises), used if sliding
      const bool slide = Fel > Ffric;
      const double ratio = Ffric / (slide ? Fel : 1.0);
      const double sFx = Ftx * ratio, sFy = Fty * ratio, sFz = Ftz * ratio;
      const double tx = -sFx / ktk, ty = -sFy / ktk, tz = -sFz / ktk;
      sx = slide ? tx : sx; sy = slide ? ty : sy; sz = slide ? tz : sz;
      Ftx = slide ? sFx : Ftx - gt * vtx;
      Fty = slide ? sFy : Fty - gt * vty;
      Ftz = slide ? sFz : Ftz - gt * vtz;
    }
    hx[k] = sx; hy[k] = sy; hz[k] = sz;
    ftx[k] += Ftx; fty[k] += Fty; ftz[k] += Ftz;
  }
}

// the loop compiled at each vector level (grainlab/simd.hpp)
template <bool L, bool R, bool C>
GRAINLAB_TARGET_AVX512 void hertz_avx512(ContactBatch& b, std::size_t base, const HertzPair* tab) {
  hertz_loop<L, R, C>(b, base, tab);
}
template <bool L, bool R, bool C>
GRAINLAB_TARGET_AVX2 void hertz_avx2(ContactBatch& b, std::size_t base, const HertzPair* tab) {
  hertz_loop<L, R, C>(b, base, tab);
}
template <bool L, bool R, bool C>
void hertz_kernel(SimdLevel level, ContactBatch& b, std::size_t base, const HertzPair* tab) {
  switch (level) {
    case SimdLevel::avx512: hertz_avx512<L, R, C>(b, base, tab); break;
    case SimdLevel::avx2: hertz_avx2<L, R, C>(b, base, tab); break;
    default: hertz_loop<L, R, C>(b, base, tab); break;
  }
}

}  // namespace

void HertzMindlin::compute(ContactBatch& b, std::size_t base) {
  if (b.n == 0) return;
  if (b.n_materials != n_mat_)
    throw RunError("contact/hertz_mindlin: batch has " + std::to_string(b.n_materials) +
                   " materials, the model's tables " + std::to_string(n_mat_) +
                   " (materials_changed was not called after the materials changed)");
  const HertzPair* tab = pairs_.data();
  const int variant = (limit_force ? 4 : 0) + (rescale_history ? 2 : 0) + (coulomb_on_total ? 1 : 0);
  switch (variant) {
    case 0: hertz_kernel<false, false, false>(simd, b, base, tab); break;
    case 1: hertz_kernel<false, false, true>(simd, b, base, tab); break;
    case 2: hertz_kernel<false, true, false>(simd, b, base, tab); break;
    case 3: hertz_kernel<false, true, true>(simd, b, base, tab); break;
    case 4: hertz_kernel<true, false, false>(simd, b, base, tab); break;
    case 5: hertz_kernel<true, false, true>(simd, b, base, tab); break;
    case 6: hertz_kernel<true, true, false>(simd, b, base, tab); break;
    default: hertz_kernel<true, true, true>(simd, b, base, tab); break;
  }
}

// The DEM step against where the stability map (docs/speed-accuracy.md) saw a consolidated
// Hertz packing blow up: between 1.5 and 1.75 x the Rayleigh step, where 2/omega of its
// normal springs lies (1.48 x by Gershgorin's bound, 1.77 x for one grain on fixed
// neighbours). The guard (/dem/dt_safety) stops far below; this says where dt sits.
std::vector<std::string> HertzMindlin::assess(const std::vector<TimeScale>& all) const {
  double dt = 0, rayleigh = 0;
  for (const auto& t : all) {
    if (t.name == "dem.time_step") dt = t.seconds;
    if (t.name == "dem.critical_step.Rayleigh") rayleigh = t.seconds;
  }
  if (!(dt > 0 && rayleigh > 0)) return {};
  std::ostringstream o;
  o << std::setprecision(3) << "advice: dt = " << dt / rayleigh
    << " x the Rayleigh step; a consolidated Hertz packing blew up between 1.5 and 1.75 x (2/omega of its "
       "springs: 1.48-1.77 x), docs/speed-accuracy.md";
  return {o.str()};
}

// Rayleigh: the shear-wave time across the smallest sphere of each material in use.
// Hertz: the duration 2.87 (m*^2/(R* E*^2 v))^(1/5) of the shortest expected impact, which
// is two equal smallest spheres meeting head-on at twice the fastest particle speed (a
// self pair has the smallest m*^2/R*), or a sphere hitting a wall at its speed plus the
// fastest wall's; speeds below impact_speed_floor are raised to it (a scene at rest still
// gets a finite estimate).
std::vector<TimeStepEstimate> HertzMindlin::critical_time_steps(const SimState& s) const {
  const Particles& P = s.particles;
  if (P.size() == 0 || n_mat_ == 0) return {};
  double vmax2 = 0;
  for (std::size_t i = 0; i < P.size(); ++i)
    vmax2 = std::max(vmax2, P.vx[i] * P.vx[i] + P.vy[i] * P.vy[i] + P.vz[i] * P.vz[i]);
  double wall_speed = 0;
  for (const Wall& w : s.walls.list) wall_speed = std::max(wall_speed, std::fabs(w.speed));
  const double vmax = std::sqrt(vmax2);
  const double v_pp = std::max(2 * vmax, impact_speed_floor);
  const double v_pw = std::max(vmax + wall_speed, impact_speed_floor);

  double t_ray = std::numeric_limits<double>::infinity(), t_hertz = t_ray;
  for (std::size_t i = 0; i < P.size(); ++i) {
    const std::size_t a = P.material[i];
    if (a >= n_mat_)
      throw RunError("contact/hertz_mindlin: particle " + std::to_string(P.id[i]) +
                     " has material index " + std::to_string(a) + " of " +
                     std::to_string(n_mat_));
    const double r = P.radius[i], m = P.mass[i];
    const double rho = m / (4.0 / 3.0 * std::numbers::pi * r * r * r);
    const double G = E_[a] / (2 * (1 + nu_[a]));
    t_ray = std::min(t_ray, std::numbers::pi * r * std::sqrt(rho / G) /
                                (0.1631 * nu_[a] + 0.8766));
    auto hertz = [](double ms, double rs, double es, double v) {
      return 2.87 * std::pow(ms * ms / (rs * es * es * v), 0.2);
    };
    t_hertz = std::min(t_hertz, hertz(0.5 * m, 0.5 * r, estar_[a * n_mat_ + a], v_pp));
    for (const Wall& w : s.walls.list)
      if (w.material < n_mat_)
        t_hertz = std::min(t_hertz, hertz(m, r, estar_[a * n_mat_ + w.material], v_pw));
  }
  return {{"Rayleigh", t_ray}, {"Hertz", t_hertz}};
}

}  // namespace grainlab::contact
