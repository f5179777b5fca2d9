// Fabric and force anisotropy recovered from synthetic contact sets of known a^r, a^n, a^t
// (binned and direct), isotropic sets, rotational invariance, and the sphere bins.
#include <gtest/gtest.h>

#include <numbers>

#include "grainlab/micromech/anisotropy.hpp"
#include "grainlab/micromech/sphere_bins.hpp"
#include "sampling.hpp"
#include "synthetic.hpp"

using namespace grainlab::micromech;
using synth::TensorSE;

namespace {

constexpr std::size_t kN = 200000;  // contacts per synthetic set (~0.1 s to draw)

synth::Model anisotropic_model() {
  synth::Model m;
  const Mat3 Q = synth::rotation(1, 2, 3, 0.4);  // off-diagonal components exercised
  m.ar = synth::deviator(0.40, -0.10, Q);
  m.an = synth::deviator(0.60, -0.15, Q);
  m.at = synth::deviator(0.30, -0.05, Q);
  return m;
}

// Delta-method standard errors of the direct estimators, per component, from the sample:
//   a^r = 7.5 (mean(nn) - I/3)                       z = 7.5 nn
//   a^n = 7.5 (F^n / f0 - I/3)                       z = 7.5 w fn (nn - F^n/f0) / f0
//   a^t = 5 sym(F^t) / f0                            z = 5 w (sym(t n) - fn sym(F^t)/f0) / f0
// (the a^r error entering through the weights w is second order and left out).
struct Errors {
  TensorSE r, n, t;
};
Errors direct_errors(const ContactSet& c, const Mat3& ar, const ForceAnisotropy& a) {
  Errors e;
  for (std::size_t k = 0; k < c.size(); ++k) {
    const Vec3 v(c.nx[k], c.ny[k], c.nz[k]);
    const Vec3 t(c.tx[k], c.ty[k], c.tz[k]);
    const Mat3 nn = v * v.transpose();
    const double w = 1.0 / (1.0 + v.dot(ar * v));
    e.r.add(7.5 * nn);
    e.n.add(7.5 * w * c.fn[k] * (nn - a.Fn / a.f0) / a.f0);
    e.t.add(5.0 * w * (sym(t * v.transpose()) - c.fn[k] * sym(a.Ft) / a.f0) / a.f0);
  }
  return e;
}

// |est - truth| <= k SE component-wise, with a floor for the bin-discretisation bias.
void expect_close(const Mat3& est, const Mat3& truth, const Mat3& se, double k, double bias,
                  const char* what) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      EXPECT_LE(std::abs(est(i, j) - truth(i, j)), k * se(i, j) + bias)
          << what << "(" << i << "," << j << "): est " << est(i, j) << " truth " << truth(i, j)
          << " SE " << se(i, j);
}

// Binned estimates average per bin and weight bins by solid angle instead of by count, a
// less efficient estimator: allow 1.5x the direct standard error. Piecewise-constant means
// over 10-degree bins add a bias of order (bin width)^2/12 ~ 2.5e-3 times the tensor's
// size; allow 0.01 absolute for it.
constexpr double kBinnedInefficiency = 1.5, kBinBias = 0.01;

}  // namespace

TEST(SphereBins, LayoutIntegratesTheSphereExactly) {
  for (int axis = 0; axis < 3; ++axis) {
    SphereBins b(axis);
    ASSERT_EQ(b.size(), 648u);
    double omega = 0;
    Vec3 m1 = Vec3::Zero();
    Mat3 m2 = Mat3::Zero();
    for (std::size_t g = 0; g < b.size(); ++g) {
      omega += b.solid_angle(g);
      m1 += b.first_moment(g);
      m2 += b.second_moment(g);
      const Vec3 c = b.centre(g);
      EXPECT_EQ(b.index(c.x(), c.y(), c.z()), g);  // a bin's centre falls in the bin
      // Gauss quadrature reproduces the exact bin solid angle (trace of the 2nd moment).
      EXPECT_NEAR(b.second_moment(g).trace(), b.solid_angle(g), 1e-14);
    }
    EXPECT_NEAR(omega, 4 * std::numbers::pi, 1e-12);
    EXPECT_LT(m1.norm(), 1e-12);
    EXPECT_LT(synth::max_abs_diff(m2, 4 * std::numbers::pi / 3 * Mat3::Identity()), 1e-12);
  }
  // The polar axis: theta = 0 along it, first polar row.
  SphereBins bz(2);
  EXPECT_EQ(bz.index(0, 0, 1) / 36, 0u);
  EXPECT_EQ(bz.index(0, 0, -1) / 36, 17u);
  EXPECT_EQ(bz.index(1, 0, 0) % 36, 0u);  // phi = 0 along n2 = x for polar z
}

TEST(FabricAnisotropy, DirectEstimatesRecoverKnownTensors) {
  const synth::Model m = anisotropic_model();
  const ContactSet c = synth::draw(m, kN, 11);
  const Mat3 ar = fabric_anisotropy(fabric_tensor(c));
  const ForceAnisotropy d = direct_force_anisotropy(c, ar);
  const Errors e = direct_errors(c, ar, d);
  expect_close(ar, m.ar, e.r.se(), 4, 0, "a^r");
  expect_close(d.an, m.an, e.n.se(), 4, 0, "a^n direct");
  expect_close(d.at, m.at, e.t.se(), 4, 0, "a^t direct");
  EXPECT_NEAR(d.f0, m.f0, 4 * 0.6 / std::sqrt(double(kN)));  // std(fn)/f0 < 0.6 here
  EXPECT_EQ(d.floored, 0u);
  EXPECT_NEAR(deviatoric_coefficient(ar), deviatoric_coefficient(m.ar), 4 * e.r.ad_scale());
  EXPECT_NEAR(deviatoric_coefficient(d.an), deviatoric_coefficient(m.an), 4 * e.n.ad_scale());
  EXPECT_NEAR(deviatoric_coefficient(d.at), deviatoric_coefficient(m.at), 4 * e.t.ad_scale());
}

TEST(FabricAnisotropy, BinnedEstimatesRecoverKnownTensors) {
  const synth::Model m = anisotropic_model();
  const ContactSet c = synth::draw(m, kN, 12);
  const Mat3 ar = fabric_anisotropy(fabric_tensor(c));
  const Errors e = direct_errors(c, ar, direct_force_anisotropy(c, ar));
  for (int axis = 0; axis < 3; ++axis) {
    SphereBins bins(axis);
    const ForceAnisotropy b = binned_force_anisotropy(bins, accumulate(bins, c));
    SCOPED_TRACE("polar axis " + std::to_string(axis));
    EXPECT_EQ(b.empty_bins, 0u);
    expect_close(b.an, m.an, kBinnedInefficiency * e.n.se(), 4, kBinBias, "a^n binned");
    expect_close(b.at, m.at, kBinnedInefficiency * e.t.se(), 4, kBinBias, "a^t binned");
    EXPECT_NEAR(b.f0, m.f0, 4 * kBinnedInefficiency * 0.6 / std::sqrt(double(kN)) + kBinBias);
  }
}

TEST(FabricAnisotropy, HistogramOfNormalsIsTheDensityE) {
  const synth::Model m = anisotropic_model();
  const ContactSet c = synth::draw(m, kN, 13);
  SphereBins bins(0);
  const OrientationHistograms h = histograms(bins, accumulate(bins, c));
  double total = 0;
  Mat3 R = Mat3::Zero();
  for (std::size_t g = 0; g < bins.size(); ++g) {
    total += h.normals[g] * bins.solid_angle(g);
    R += h.normals[g] * bins.second_moment(g);
  }
  EXPECT_NEAR(total, 1.0, 1e-12);  // a probability density on the sphere
  // Its second moment is the fabric tensor, up to the within-bin spread of n n
  // (second order in the 10-degree bin width: < 2e-3).
  EXPECT_LT(synth::max_abs_diff(R, fabric_tensor(c)), 2e-3);
  // Per-bin: E_g against (1/4pi)(1 + a^r:nn) at the centre. Each bin holds ~2N/648 * ratio
  // samples, Poisson: relative error 1/sqrt(count). Check the solid-angle-weighted RMS of
  // the relative error over the bins against its expectation sqrt(mean 1/count).
  double se2 = 0, rel2 = 0, wsum = 0;
  const OrientationHistograms hh = h;
  const BinSums s = accumulate(bins, c);
  for (std::size_t g = 0; g < bins.size(); ++g) {
    const Vec3 v = bins.centre(g);
    const double model = (1.0 + v.dot(m.ar * v)) / (4 * std::numbers::pi);
    const double w = bins.solid_angle(g);
    rel2 += w * std::pow(hh.normals[g] / model - 1.0, 2);
    se2 += w / s.count[g];
    wsum += w;
  }
  EXPECT_LT(std::sqrt(rel2 / wsum), 1.5 * std::sqrt(se2 / wsum) + 0.01);
}

TEST(FabricAnisotropy, IsotropicSetHasDeviatoricCoefficientsWithinSamplingError) {
  synth::Model m;  // all anisotropies zero
  const ContactSet c = synth::draw(m, kN, 21);
  const Mat3 ar = fabric_anisotropy(fabric_tensor(c));
  const ForceAnisotropy d = direct_force_anisotropy(c, ar);
  SphereBins bins(0);
  const ForceAnisotropy b = binned_force_anisotropy(bins, accumulate(bins, c));
  const Errors e = direct_errors(c, ar, d);
  // With a zero true tensor a_d^2 ~ (scale^2 / 5) chi^2_5: a_d < 3 scale fails with
  // probability P(chi^2_5 > 45) ~ 1e-8.
  EXPECT_LT(deviatoric_coefficient(ar), 3 * e.r.ad_scale());
  EXPECT_LT(deviatoric_coefficient(d.an), 3 * e.n.ad_scale());
  EXPECT_LT(deviatoric_coefficient(d.at), 3 * e.t.ad_scale());
  EXPECT_LT(deviatoric_coefficient(b.an), 3 * kBinnedInefficiency * e.n.ad_scale());
  EXPECT_LT(deviatoric_coefficient(b.at), 3 * kBinnedInefficiency * e.t.ad_scale());
  // And the scale itself is small at this N (~7.5/sqrt(N) for a^r).
  EXPECT_LT(e.r.ad_scale(), 0.03);
}

TEST(FabricAnisotropy, RotationRotatesTensorsAndKeepsDeviatoricCoefficients) {
  const synth::Model m = anisotropic_model();
  const ContactSet c = synth::draw(m, kN / 4, 31);
  const Mat3 Q = synth::random_rotation(5);
  const ContactSet cr = synth::rotate(c, Q);

  const Mat3 R = fabric_tensor(c), Rr = fabric_tensor(cr);
  const Mat3 ar = fabric_anisotropy(R), arr = fabric_anisotropy(Rr);
  const ForceAnisotropy d = direct_force_anisotropy(c, ar), dr = direct_force_anisotropy(cr, arr);
  // Direct estimates are sums over contacts: exact covariance up to round-off.
  EXPECT_LT(synth::max_abs_diff(Rr, Q * R * Q.transpose()), 1e-12);
  EXPECT_LT(synth::max_abs_diff(dr.an, Q * d.an * Q.transpose()), 1e-10);
  EXPECT_LT(synth::max_abs_diff(dr.at, Q * d.at * Q.transpose()), 1e-10);
  EXPECT_NEAR(deviatoric_coefficient(arr), deviatoric_coefficient(ar), 1e-12);
  EXPECT_NEAR(deviatoric_coefficient(dr.an), deviatoric_coefficient(d.an), 1e-10);
  EXPECT_NEAR(deviatoric_coefficient(dr.at), deviatoric_coefficient(d.at), 1e-10);
  const Principal p = principal(R), pr = principal(Rr);
  EXPECT_LT((pr.values - p.values).cwiseAbs().maxCoeff(), 1e-12);
  // The major direction rotates with the assembly (up to sign).
  EXPECT_NEAR(std::abs(pr.vectors.col(0).dot(Q * p.vectors.col(0))), 1.0, 1e-9);

  // Binned estimates see the same contacts through a different bin layout: they agree
  // within the binned sampling error (the same tolerance as against the truth).
  SphereBins bins(0);
  const ForceAnisotropy b = binned_force_anisotropy(bins, accumulate(bins, c));
  const ForceAnisotropy br = binned_force_anisotropy(bins, accumulate(bins, cr));
  const Errors e = direct_errors(c, ar, d);
  expect_close(br.an, Q * b.an * Q.transpose(), Mat3::Constant(kBinnedInefficiency * e.n.se().maxCoeff()), 4,
               kBinBias, "rotated binned a^n");
  EXPECT_NEAR(deviatoric_coefficient(br.an), deviatoric_coefficient(b.an),
              4 * kBinnedInefficiency * e.n.ad_scale() + kBinBias);
  EXPECT_NEAR(deviatoric_coefficient(br.at), deviatoric_coefficient(b.at),
              4 * kBinnedInefficiency * e.t.ad_scale() + kBinBias);
}

TEST(FabricAnisotropy, EmptyBinsAreFilledAndCounted) {
  // Two contacts only: most bins are empty; the estimate stays finite, f0 is the mean.
  ContactSet c;
  c.push(1, 0, 0, 2.0, 0, 0, 0, 2, 0, 0);
  c.push(0, 1, 0, 4.0, 0, 0, 0, 0, 2, 0);
  SphereBins bins(2);
  const ForceAnisotropy b = binned_force_anisotropy(bins, accumulate(bins, c));
  EXPECT_EQ(b.empty_bins, 648u - 4u);  // each contact fills its bin at +n and at -n
  EXPECT_TRUE(std::isfinite(b.an.sum()));
  EXPECT_NEAR(b.f0, 3.0, 1e-12);  // all four occupied bins have equal solid angle
}
