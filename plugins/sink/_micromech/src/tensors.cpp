#include "grainlab/micromech/tensors.hpp"

#include <cmath>

namespace grainlab::micromech {

Principal principal(const Mat3& a) {
  Eigen::SelfAdjointEigenSolver<Mat3> es(sym(a));
  Principal p;
  // Eigen sorts ascending; records want sigma_1 (largest) first.
  for (int k = 0; k < 3; ++k) {
    p.values(k) = es.eigenvalues()(2 - k);
    Vec3 v = es.eigenvectors().col(2 - k);
    Eigen::Index imax = 0;
    v.cwiseAbs().maxCoeff(&imax);
    if (v(imax) < 0) v = -v;
    p.vectors.col(k) = v;
  }
  return p;
}

double deviatoric_coefficient(const Mat3& a) {
  const Mat3 s = sym(a);
  return std::sqrt(1.5 * s.cwiseProduct(s).sum());
}

StressInvariants invariants(const Mat3& sigma) {
  StressInvariants r;
  r.principal = principal(sigma);
  const double s1 = r.principal.values(0), s2 = r.principal.values(1), s3 = r.principal.values(2);
  r.p = sigma.trace() / 3.0;
  r.q = s1 - s3;
  r.sin_phi = (s1 + s3) > 0 ? (s1 - s3) / (s1 + s3) : 0.0;
  r.b = r.q > 0 ? (s2 - s3) / r.q : 0.0;
  return r;
}

}  // namespace grainlab::micromech
