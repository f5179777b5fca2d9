// Strong and weak networks: the split at the mean normal force and their fabric tensors.
#include <gtest/gtest.h>

#include "grainlab/micromech/strong_weak.hpp"
#include "lattice.hpp"
#include "synthetic.hpp"

using namespace grainlab::micromech;

TEST(StrongWeak, LatticeSplitsByAxis) {
  // Forces 1, 2, 4 along x, y, z in equal numbers: mean 7/3, so only the z contacts are
  // strong; the strong fabric is zz, the weak one (xx + yy)/2.
  synth::Lattice L;
  const StrongWeak sw = strong_weak(L.pairs());
  const std::size_t per_axis = std::size_t(L.n * L.n * (L.n - 1));
  EXPECT_NEAR(sw.mean_fn, 7.0 / 3.0, 1e-12);
  EXPECT_EQ(sw.strong.contacts, per_axis);
  EXPECT_EQ(sw.weak.contacts, 2 * per_axis);
  EXPECT_NEAR(sw.strong.R(2, 2), 1.0, 1e-15);
  EXPECT_NEAR(sw.weak.R(0, 0), 0.5, 1e-15);
  EXPECT_NEAR(sw.weak.R(1, 1), 0.5, 1e-15);
  EXPECT_NEAR(sw.strong_force_share, 4.0 / 7.0, 1e-12);
  // threshold 0.4: cut at 0.93, everything is strong
  EXPECT_EQ(strong_weak(L.pairs(), 0.4).weak.contacts, 0u);
}

TEST(StrongWeak, StrongNetworkCarriesTheForceAnisotropy) {
  // Normal forces larger along the major direction (a^n) and an isotropic fabric: the
  // strong network's fabric is anisotropic along that direction, the weak one opposite;
  // the fabrics, weighted by their counts, add up to the whole.
  synth::Model m;
  m.an = synth::deviator(0.8, -0.4, Mat3::Identity());
  const ContactSet c = synth::draw(m, 100000, 51);
  const StrongWeak sw = strong_weak(c);
  const double ns = double(sw.strong.contacts), nw = double(sw.weak.contacts);
  EXPECT_GT(sw.strong.R(0, 0), 1.0 / 3.0 + 0.05);  // sampling error of R ~ 0.3/sqrt(N) ~ 1e-3
  EXPECT_LT(sw.weak.R(0, 0), 1.0 / 3.0 - 0.02);
  Mat3 whole = Mat3::Zero();
  for (std::size_t k = 0; k < c.size(); ++k) {
    const Vec3 v(c.nx[k], c.ny[k], c.nz[k]);
    whole += v * v.transpose();
  }
  whole /= double(c.size());
  EXPECT_LT(synth::max_abs_diff((ns * sw.strong.R + nw * sw.weak.R) / (ns + nw), whole), 1e-12);
}
