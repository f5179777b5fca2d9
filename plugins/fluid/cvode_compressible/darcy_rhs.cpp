// The Darcy system's right-hand side and analytic Jacobian (darcy_system.hpp).
#include <algorithm>
#include <cmath>

#include "darcy_core.hpp"
#include "grainlab/fluid/number_text.hpp"
#include "darcy_system.hpp"

namespace grainlab::fluid {

std::int64_t CsrPattern::at(std::size_t r, std::size_t c) const {
  for (auto q = row[r]; q < row[r + 1]; ++q)
    if (col[std::size_t(q)] == std::int64_t(c)) return q;
  return -1;
}

void DarcySystem::build_pattern(const mesh::StructuredMesh& m) {
  const std::size_t n = m.cells();
  const std::array<std::size_t, 3> stride{1, std::size_t(m.n(0)), std::size_t(m.n(0)) * std::size_t(m.n(1))};
  pat_.row.assign(n + 1, 0);
  pat_.col.clear();
  pat_.diag.assign(n, 0);
  for (std::size_t c = 0; c < n; ++c) {
    const auto ijk = m.ijk(c);
    std::vector<std::int64_t> cols{std::int64_t(c)};
    for (int a = 0; a < 3; ++a) {
      if (ijk[a] > 0) cols.push_back(std::int64_t(c - stride[a]));
      if (ijk[a] + 1 < m.n(a)) cols.push_back(std::int64_t(c + stride[a]));
    }
    std::sort(cols.begin(), cols.end());
    for (auto q : cols) {
      if (q == std::int64_t(c)) pat_.diag[c] = std::int64_t(pat_.col.size());
      pat_.col.push_back(q);
    }
    pat_.row[c + 1] = std::int64_t(pat_.col.size());
  }
  for (auto* v : {&p_, &rho_, &af_, &dpdy_, &r_}) v->assign(n, 0.0);
}

void DarcySystem::set_interval(const mesh::StructuredMesh& m, const SolidCells& s, double dt,
                               const DarcyOptions& o) {
  const std::size_t n = m.cells();
  dt_ = dt, rho0_ = o.rho0, C_f_ = o.C_f;
  problem_.clear();  // a rejected state of an earlier interval says nothing of this one
  vf0_.resize(n), vf1_.resize(n);
  v0_ = m.old_volumes(), v1_ = m.volumes();
  std::vector<double> k(n);
  for (std::size_t c = 0; c < n; ++c) {
    vf0_[c] = s.af_old[c] * v0_[c];
    vf1_[c] = s.af[c] * v1_[c];
    k[c] = o.mu * s.af[c] * s.af[c] / s.B[c];  // the drag law's permeability (B > 0 checked)
  }
  const std::array<std::size_t, 3> stride{1, std::size_t(m.n(0)), std::size_t(m.n(0)) * std::size_t(m.n(1))};
  faces_.clear(), drains_.clear();
  for (std::size_t c = 0; c < n; ++c) {
    const auto ijk = m.ijk(c);
    for (int a = 0; a < 3; ++a) {
      const auto& x = m.centres(a);
      const auto& node = m.nodes(a);
      const int i = ijk[a];
      auto fidx = [&](int pos) {
        auto q = ijk;
        q[a] = pos;
        return m.face_index(a, q[0], q[1], q[2]);
      };
      if (i + 1 < m.n(a)) {  // the upper face of c, shared with N
        const std::size_t f = fidx(i + 1), N = c + stride[a];
        const double A = m.face_areas(a)[f];
        const double kf = 2 * k[c] * k[N] / (k[c] + k[N]);  // harmonic mean
        // The solid's volume flux with the face's area averaged over the move, the area of
        // its swept volume: a solid moving with the mesh then crosses no face, whatever the
        // transverse strain (with the end area it did, by dx dA / 2).
        const double vsA = 0.5 * (s.vs[a][c] + s.vs[a][N]) * m.mean_face_areas(a)[f];
        faces_.push_back({c, N, kf * A / (o.mu * (x[i + 1] - x[i])), vsA - m.swept(a)[f] / dt,
                          pat_.at(c, c), pat_.at(c, N), pat_.at(N, c), pat_.at(N, N)});
      }
      for (int side = 0; side < 2; ++side) {
        const bool on_face = side == 0 ? i == 0 : i + 1 == m.n(a);
        const FaceCondition& fc = o.faces[a][side];
        if (!on_face || !fc.drained) continue;  // sealed: no flux at all
        const double A = m.face_areas(a)[fidx(side == 0 ? 0 : m.n(a))];
        const double half = 0.5 * (node[i + 1] - node[i]);
        drains_.push_back({c, k[c] * A / (o.mu * half), fc.p, pat_.diag[c]});
      }
    }
  }
}

bool DarcySystem::cell_state(double t, const double* y) {
  const double w = t / dt_;  // fraction of the interval: V_f and V linear in time
  for (std::size_t c = 0; c < vf1_.size(); ++c) {
    const double vf = vf0_[c] * (1 - w) + vf1_[c] * w;  // exact at both ends
    const double v = v0_[c] * (1 - w) + v1_[c] * w;
    dpdy_[c] = vf1_[c] / vf;
    p_[c] = y[c] * dpdy_[c];
    rho_[c] = rho0_ + C_f_ * p_[c];
    af_[c] = vf / v;
    if (!(vf > 0) || !(rho_[c] > 0) || !std::isfinite(p_[c])) {
      problem_ = "cell " + number(double(c)) + " at t = " + number(t) + " s: pore volume " + number(vf) +
                 " m^3, density " + number(rho_[c]) + " kg/m^3, pressure " + number(p_[c]) + " Pa";
      return false;
    }
  }
  return true;
}

int DarcySystem::rhs(double t, const double* y, double* ydot) {
  if (!cell_state(t, y)) return 1;
  const std::size_t n = vf1_.size();
  // dm/dt accumulated in r_, less rho0 dV_f/dt (the scaled state's offset).
  for (std::size_t c = 0; c < n; ++c) r_[c] = -rho0_ * (vf1_[c] - vf0_[c]) / dt_;
  for (const Face& f : faces_) {
    const double F = 0.5 * (rho_[f.P] + rho_[f.N]) *
                     (f.T * (p_[f.P] - p_[f.N]) + 0.5 * (af_[f.P] + af_[f.N]) * f.W);
    r_[f.P] -= F;
    r_[f.N] += F;
  }
  for (const Drain& d : drains_) {
    const double rho_b = rho0_ + C_f_ * d.pb;
    r_[d.P] -= 0.5 * (rho_[d.P] + rho_b) * d.T * (p_[d.P] - d.pb);
  }
  for (std::size_t c = 0; c < n; ++c) {
    ydot[c] = r_[c] / (C_f_ * vf1_[c]);
    if (!std::isfinite(ydot[c])) {
      problem_ = "cell " + number(double(c)) + " at t = " + number(t) + " s: mass rate " + number(r_[c]) +
                 " kg/s (pressure " + number(p_[c]) + " Pa)";
      return 1;
    }
  }
  return 0;
}

int DarcySystem::jacobian(double t, const double* y, double* vals) {
  if (!cell_state(t, y)) return 1;
  std::fill(vals, vals + pat_.nnz(), 0.0);
  // F = rho_f G: dF/dy_X = (drho_X/dy_X / 2) G + rho_f dG/dy_X, drho/dy = C_f dp/dy.
  for (const Face& f : faces_) {
    const double rf = 0.5 * (rho_[f.P] + rho_[f.N]);
    const double G = f.T * (p_[f.P] - p_[f.N]) + 0.5 * (af_[f.P] + af_[f.N]) * f.W;
    const double dP = (0.5 * C_f_ * G + rf * f.T) * dpdy_[f.P];
    const double dN = (0.5 * C_f_ * G - rf * f.T) * dpdy_[f.N];
    const double sP = 1 / (C_f_ * vf1_[f.P]), sN = 1 / (C_f_ * vf1_[f.N]);
    vals[f.pp] -= dP * sP;
    vals[f.pn] -= dN * sP;
    vals[f.np] += dP * sN;
    vals[f.nn] += dN * sN;
  }
  for (const Drain& d : drains_) {
    const double rf = 0.5 * (rho_[d.P] + rho0_ + C_f_ * d.pb);
    const double dP = (0.5 * C_f_ * d.T * (p_[d.P] - d.pb) + rf * d.T) * dpdy_[d.P];
    vals[d.pp] -= dP / (C_f_ * vf1_[d.P]);
  }
  return 0;
}

void DarcySystem::to_state(const std::vector<double>& mass, double* y) const {
  for (std::size_t c = 0; c < vf1_.size(); ++c) y[c] = (mass[c] - rho0_ * vf0_[c]) / (C_f_ * vf1_[c]);
}

void DarcySystem::to_mass(const double* y, std::vector<double>& mass) const {
  for (std::size_t c = 0; c < vf1_.size(); ++c) mass[c] = rho0_ * vf1_[c] + C_f_ * vf1_[c] * y[c];
}

}  // namespace grainlab::fluid
