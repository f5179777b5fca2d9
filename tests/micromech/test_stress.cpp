// Love-Weber stress (Eq. 39) against exact values, stress invariants, and the
// stress-force-fabric relation (Eq. 40) against Love-Weber on synthetic assemblies.
#include <gtest/gtest.h>

#include "grainlab/micromech/anisotropy.hpp"
#include "grainlab/micromech/love_weber.hpp"
#include "grainlab/micromech/sff.hpp"
#include "grainlab/micromech/sphere_bins.hpp"
#include "lattice.hpp"
#include "sampling.hpp"
#include "synthetic.hpp"

using namespace grainlab::micromech;

TEST(LoveWeber, CubicLatticeWithWallsGivesTheBoundaryStress) {
  synth::Lattice L;
  ContactSet all = L.pairs();
  all.append(L.walls());
  const Mat3 s = love_weber(all, L.volume());
  for (int a = 0; a < 3; ++a)  // exact up to round-off
    EXPECT_NEAR(s(a, a), L.exact_stress(a), 1e-12 * L.exact_stress(2)) << "axis " << a;
  EXPECT_LT((s - Mat3(s.diagonal().asDiagonal())).cwiseAbs().maxCoeff(), 1e-9);

  // Without the wall contacts the boundary layer's share is missing: the pair sum is
  // F n^2 (n-1) spacing / V, i.e. the lattice part of the box length only.
  const Mat3 sp = love_weber(L.pairs(), L.volume());
  for (int a = 0; a < 3; ++a)
    EXPECT_NEAR(sp(a, a), L.exact_stress(a) * (L.n - 1) * L.spacing() / L.length(),
                1e-12 * L.exact_stress(2));
}

TEST(LoveWeber, RotatesWithTheAssembly) {
  synth::Lattice L;
  ContactSet all = L.pairs();
  all.append(L.walls());
  const Mat3 Q = synth::random_rotation(3);
  const Mat3 s = love_weber(all, L.volume());
  const Mat3 sr = love_weber(synth::rotate(all, Q), L.volume());
  EXPECT_LT(synth::max_abs_diff(sr, Q * s * Q.transpose()), 1e-9 * s.norm());
  const StressInvariants a = invariants(s), b = invariants(sr);
  EXPECT_NEAR(a.p, b.p, 1e-12 * a.p);
  EXPECT_NEAR(a.q, b.q, 1e-9 * a.p);
  EXPECT_NEAR(a.sin_phi, b.sin_phi, 1e-9);
}

TEST(LoveWeber, RejectsANonPositiveVolume) {
  synth::Lattice L;
  EXPECT_THROW(love_weber(L.pairs(), 0.0), std::invalid_argument);
}

TEST(StressInvariants, KnownPrincipalStresses) {
  const Mat3 Q = synth::rotation(1, -1, 2, 0.7);
  const Mat3 s = Q * Vec3(300, 200, 100).asDiagonal() * Q.transpose();
  const StressInvariants i = invariants(s);
  EXPECT_NEAR(i.principal.values(0), 300, 1e-10);
  EXPECT_NEAR(i.principal.values(2), 100, 1e-10);
  EXPECT_NEAR(i.p, 200, 1e-10);
  EXPECT_NEAR(i.q, 200, 1e-10);
  EXPECT_NEAR(i.sin_phi, 0.5, 1e-12);  // (300 - 100) / (300 + 100)
  EXPECT_NEAR(i.b, 0.5, 1e-12);
  EXPECT_NEAR(std::abs(i.principal.vectors.col(0).dot(Q.col(0))), 1.0, 1e-12);
}

TEST(Sff, NoAnisotropyGivesTheIsotropicStressExactly) {
  SffScale s{3.0, 0.5};
  const Mat3 z = Mat3::Zero();
  EXPECT_LT(synth::max_abs_diff(sff_stress(s, 2.0, z, z, z), Mat3::Identity()), 1e-15);
}

namespace {
// p from Love-Weber over particle pairs (spheres: t is normal to b, so only fn |b| counts).
double p_lw(const ContactSet& c, double V) { return love_weber(c, V).trace() / 3.0; }
}  // namespace

TEST(Sff, MeanStressEqualsLoveWeberOnAnIsotropicSet) {
  // The m_v / l0 pairing check (docs/micromechanics.md): m_v = 2 N_c / V with l0 the mean
  // contact-vector length (|b|/2) reproduces p_LW; m_v = 2 N_c / V with the branch length
  // would give 2 p_LW, and N_c / V with |b|/2 would give p_LW / 2.
  synth::Model m;
  const std::size_t N = 200000;
  const ContactSet c = synth::draw(m, N, 41);
  const double V = 1e3;
  const Mat3 ar = fabric_anisotropy(fabric_tensor(c));
  const ForceAnisotropy d = direct_force_anisotropy(c, ar);
  SphereBins bins(0);
  const ForceAnisotropy b = binned_force_anisotropy(bins, accumulate(bins, c));
  const SffScale sc = sff_scale(c, V);
  const double p_sff_direct = sff_stress(sc, d.f0, ar, d.an, d.at).trace() / 3.0;
  const double p_sff_binned = sff_stress(sc, b.f0, ar, b.an, b.at).trace() / 3.0;
  const double p = p_lw(c, V);
  // p_SFF / p_LW - 1 is the relative error of f0 against the plain mean fn: fn = f0 m with
  // m ~ U[0.5, 1.5] (std 0.29), so SE = 0.29/sqrt(N) direct (~6.5e-4), 1.5x that binned;
  // allow 4 SE.
  const double se = 0.29 / std::sqrt(double(N));
  EXPECT_NEAR(p_sff_direct / p, 1.0, 4 * se);
  EXPECT_NEAR(p_sff_binned / p, 1.0, 4 * 1.5 * se);
  EXPECT_NEAR(sc.l0, 1.0, 1e-3);  // half of |b| = 2 r (1 - 1e-3 u), r = 1
}

TEST(Sff, ReproducesLoveWeberOnAnAnisotropicModelAssembly) {
  // For contacts drawn from the second-order distributions, the symmetric part of Eq. 40 is
  // the exact surface integral m_v l0 int E (fn nn + ft n) dOmega (worked out in
  // docs/micromechanics.md), so SFF and Love-Weber agree within sampling error.
  synth::Model m;
  const Mat3 Q = synth::rotation(2, 1, -1, 0.9);
  m.ar = synth::deviator(0.40, -0.10, Q);
  m.an = synth::deviator(0.60, -0.15, Q);
  m.at = synth::deviator(0.30, -0.05, Q);
  const std::size_t N = 200000;
  const ContactSet c = synth::draw(m, N, 42);
  const double V = 1e3;
  const Mat3 lw = sym(love_weber(c, V));
  synth::TensorSE se;  // standard error of each Love-Weber component: f (x) b / V per contact
  for (std::size_t k = 0; k < c.size(); ++k) {
    const Vec3 n(c.nx[k], c.ny[k], c.nz[k]), t(c.tx[k], c.ty[k], c.tz[k]),
        b(c.bx[k], c.by[k], c.bz[k]);
    se.add(sym((c.fn[k] * n + t) * b.transpose()) * double(N) / V);
  }
  const Mat3 ar = fabric_anisotropy(fabric_tensor(c));
  const ForceAnisotropy d = direct_force_anisotropy(c, ar);
  SphereBins bins(0);
  const ForceAnisotropy bb = binned_force_anisotropy(bins, accumulate(bins, c));
  const SffScale sc = sff_scale(c, V);
  const Mat3 sd = sym(sff_stress(sc, d.f0, ar, d.an, d.at));
  const Mat3 sb = sym(sff_stress(sc, bb.f0, ar, bb.an, bb.at));
  // The SFF estimate carries its own sampling error of the same order as Love-Weber's:
  // allow 6 SE of the Love-Weber component (4 SE of a difference of two such estimates),
  // plus, for the binned one, the 1 % bin-discretisation bias of a^n and a^t (times p).
  const Mat3 tol = 6 * se.se();
  const double p = lw.trace() / 3;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      EXPECT_NEAR(sd(i, j), lw(i, j), tol(i, j)) << "direct (" << i << "," << j << ")";
      EXPECT_NEAR(sb(i, j), lw(i, j), 1.5 * tol(i, j) + 0.01 * p) << "binned (" << i << "," << j << ")";
    }
  const StressInvariants il = invariants(lw), id = invariants(sd), ib = invariants(sb);
  EXPECT_NEAR(id.sin_phi / il.sin_phi, 1.0, 0.02);
  EXPECT_NEAR(ib.sin_phi / il.sin_phi, 1.0, 0.03);
}
