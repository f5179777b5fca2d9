// contact/linear_spring_dashpot: kernel and tables. Equations in docs/contact-models.md.
#include "linear_spring_dashpot.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "grainlab/contact/clipped_damping.hpp"
#include "grainlab/contact/pair_materials.hpp"
#include "grainlab/errors.hpp"

namespace grainlab::contact {

void LinearSpringDashpot::setup(Setup& s) {
  kn = s.params.num("kn");
  const double kt_abs = s.params.num("kt");
  kt = kt_abs > 0 ? kt_abs : s.params.num("kt_over_kn") * kn;
  limit_force = s.params.flag("limit_force");
  tangential_damping = s.params.flag("tangential_damping");
  if (!(kn > 0)) throw InputError(s.params.pointer() + "/kn: must be > 0 N/m");
  clipped_calibration = read_clipped_calibration(s.params, limit_force);
}

std::vector<HistoryDecl> LinearSpringDashpot::history() const {
  return {{"lsd_dt_x"}, {"lsd_dt_y"}, {"lsd_dt_z"}};
}

void LinearSpringDashpot::materials_changed(const Materials& m, const Walls&) {
  const std::size_t n = m.size();
  n_mat_ = n;
  pairs_.assign(n * n, {});
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = 0; b < n; ++b) {
      // damping ratio zeta = -beta. Unclipped: e = exp(-pi zeta / sqrt(1 - zeta^2)) of the
      // damped linear oscillator; clipped: Schwager and Poeschel's closed form inverted
      // (clipped_damping.hpp)
      const double e = pair_restitution(m, a, b);
      const double zeta = clipped_calibration
                              ? linear_clipped_zeta(e, "materials " + m.names[a] + " and " + m.names[b])
                              : -restitution_beta(e);
      LinearPair& p = pairs_[a * n + b];
      p.gn_coef = 2.0 * zeta * std::sqrt(kn);
      p.gt_coef = tangential_damping ? 2.0 * zeta * std::sqrt(kt) : 0.0;
      p.mu_s = pair_friction(m, a, b);
    }
}

void LinearSpringDashpot::compute(ContactBatch& b, std::size_t base) {
  if (b.n == 0) return;
  if (b.n_materials != n_mat_)
    throw RunError("contact/linear_spring_dashpot: batch has " + std::to_string(b.n_materials) +
                   " materials, the model's tables " + std::to_string(n_mat_));
  const LinearPair* tab = pairs_.data();
  double* hx = b.history[base].data();
  double* hy = b.history[base + 1].data();
  double* hz = b.history[base + 2].data();
  const std::uint16_t* pt = b.pair_type.data();
  const double *nx = b.nx.data(), *ny = b.ny.data(), *nz = b.nz.data();
  const double *ov = b.overlap.data(), *meff = b.meff.data();
  const double *vx = b.vx.data(), *vy = b.vy.data(), *vz = b.vz.data();
  double *fn = b.fn.data(), *ftx = b.ftx.data(), *fty = b.fty.data(), *ftz = b.ftz.data();
  double* kno = b.kn.data();
  const double dt = b.dt, knc = kn, ktc = kt;
  const bool limit = limit_force;
  // every pair of the batch touches; the engine may call this on slices from several
  // threads at once, so the loop is serial and writes only the batch
  const std::size_t n = b.n;

  for (std::size_t k = 0; k < n; ++k) {
    const double d = ov[k];
    const LinearPair& p = tab[pt[k]];
    const double ex = nx[k], ey = ny[k], ez = nz[k];
    const double sm = std::sqrt(meff[k]);
    const double gn = p.gn_coef * sm, gt = p.gt_coef * sm;
    const double vn = vx[k] * ex + vy[k] * ey + vz[k] * ez;
    double Fn = knc * d - gn * vn;
    if (limit && Fn < 0) Fn = 0;
    fn[k] += Fn;
    kno[k] = knc;
    // tangential spring as in hertz_mindlin (LIGGGHTS history: add, then project)
    const double vtx = vx[k] - vn * ex, vty = vy[k] - vn * ey, vtz = vz[k] - vn * ez;
    double sx = hx[k] + vtx * dt, sy = hy[k] + vty * dt, sz = hz[k] + vtz * dt;
    const double r = sx * ex + sy * ey + sz * ez;
    sx -= r * ex; sy -= r * ey; sz -= r * ez;
    const double smag = std::sqrt(sx * sx + sy * sy + sz * sz);
    double Ftx = -ktc * sx, Fty = -ktc * sy, Ftz = -ktc * sz;
    const double Fel = ktc * smag, Ffric = p.mu_s * std::fabs(Fn);
    if (Fel > Ffric) {
      if (smag != 0) {
        const double ratio = Ffric / Fel;
        Ftx *= ratio; Fty *= ratio; Ftz *= ratio;
        sx = -Ftx / ktc; sy = -Fty / ktc; sz = -Ftz / ktc;
      } else {
        Ftx = Fty = Ftz = 0;
      }
    } else {
      Ftx -= gt * vtx; Fty -= gt * vty; Ftz -= gt * vtz;
    }
    hx[k] = sx; hy[k] = sy; hz[k] = sz;
    ftx[k] += Ftx; fty[k] += Fty; ftz[k] += Ftz;
  }
}

// sqrt(m_min / k) with k the stiffer spring: the undamped oscillator of two smallest
// spheres is stable below sqrt(2) times this and lasts pi / sqrt(2) = 2.2 times this.
std::vector<TimeStepEstimate> LinearSpringDashpot::critical_time_steps(const SimState& s) const {
  if (s.particles.size() == 0) return {};
  const double mmin = *std::min_element(s.particles.mass.begin(), s.particles.mass.end());
  return {{"linear spring", std::sqrt(mmin / std::max(kn, kt))}};
}

}  // namespace grainlab::contact
