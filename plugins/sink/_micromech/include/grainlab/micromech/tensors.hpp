#pragma once
// Small 3x3 tensor helpers: principal decomposition, deviatoric coefficient, stress
// invariants.
#include <Eigen/Dense>

namespace grainlab::micromech {

using Mat3 = Eigen::Matrix3d;
using Vec3 = Eigen::Vector3d;

// Eigen-decomposition of the symmetric part of a tensor. values(0) >= values(1) >= values(2);
// vectors.col(k) is the unit direction of values(k), signed so that its largest-magnitude
// component is positive (a direction has no sign; this makes records comparable in time).
struct Principal {
  Vec3 values = Vec3::Zero();
  Mat3 vectors = Mat3::Identity();
};
Principal principal(const Mat3& a);

inline Mat3 sym(const Mat3& a) { return 0.5 * (a + a.transpose()); }

// a_d = sqrt( (3/2) a_ij a_ij ) of the symmetric part (Eqs. 36-38). For the deviatoric
// anisotropy tensors a^r, a^n, a^t.
double deviatoric_coefficient(const Mat3& a);

// What the macro outputs take from a stress tensor (compression positive).
struct StressInvariants {
  Principal principal;  // sigma_1 >= sigma_2 >= sigma_3 and their directions
  double p = 0;         // mean stress tr(sigma)/3
  double q = 0;         // sigma_1 - sigma_3
  double sin_phi = 0;   // (sigma_1 - sigma_3) / (sigma_1 + sigma_3); 0 if that sum is <= 0
  double b = 0;         // (sigma_2 - sigma_3) / (sigma_1 - sigma_3); 0 if q == 0
};
StressInvariants invariants(const Mat3& sigma);

}  // namespace grainlab::micromech
