#pragma once
// The orientation bins of the unit sphere (paper section 4.2: 36 azimuthal x 18 polar) and
// the binned estimates of the force anisotropy (Eqs. 29-35).
//
// Orientation (Eq. 26): n1 = cos(theta), n2 = cos(phi) sin(theta), n3 = sin(phi) sin(theta),
// with n1 along the global axis `polar_axis` (0 = x, 1 = y, 2 = z) and (n1, n2, n3) a cyclic,
// right-handed permutation of (x, y, z): polar x -> (x, y, z), y -> (y, z, x), z -> (z, x, y).
// Bins are equal in angle (10 x 10 degrees by default): polar index it covers
// theta in [it, it+1) * pi/n_polar, azimuthal index ip covers phi in [ip, ip+1) * 2 pi/n_azimuth.
// Flat bin index g = it * n_azimuth + ip (row-major [polar][azimuth]).
//
// Each contact is counted twice, at +n with (fn, t) and at -n with (fn, -t) (the other
// particle's view), so every distribution is centrally symmetric.
#include <array>
#include <cstddef>
#include <vector>

#include "grainlab/micromech/anisotropy.hpp"
#include "grainlab/micromech/contact_set.hpp"
#include "grainlab/micromech/tensors.hpp"

namespace grainlab::micromech {

class SphereBins {
 public:
  explicit SphereBins(int polar_axis = 0, int n_azimuth = 36, int n_polar = 18);
  int polar_axis() const { return axis_; }
  int n_azimuth() const { return na_; }
  int n_polar() const { return np_; }
  std::size_t size() const { return omega_.size(); }
  std::size_t index(double x, double y, double z) const;  // bin of a unit vector (global)
  double solid_angle(std::size_t g) const { return omega_[g]; }
  // Exact integrals over bin g (Gauss-Legendre): int n dOmega and int n n dOmega, global axes.
  const Vec3& first_moment(std::size_t g) const { return m1_[g]; }
  const Mat3& second_moment(std::size_t g) const { return m2_[g]; }
  // Centre direction of bin g (global axes), for plots.
  Vec3 centre(std::size_t g) const;

 private:
  Vec3 to_global(double l1, double l2, double l3) const;
  int axis_, na_, np_;
  double dphi_, dtheta_;
  std::vector<double> omega_;
  std::vector<Vec3> m1_;
  std::vector<Mat3> m2_;
};

// Per-bin sums of the symmetrised contacts.
struct BinSums {
  std::vector<double> count, fn, ft_mag, ftx, fty, ftz;
  std::size_t contacts = 0;  // contacts accumulated (each counted in two bins)
};
BinSums accumulate(const SphereBins& bins, const ContactSet& c);

// The three distributions of the paper's Figs. 14-16, one value per bin, shape
// [n_polar][n_azimuth]:
//   normals: contact-normal frequency density E(Omega_g) = count_g / (2 N_c dOmega_g)
//            (sum_g E_g dOmega_g = 1; isotropic: 1/(4 pi))
//   mean_fn: mean normal force of the bin's contacts (NaN if the bin is empty)
//   mean_ft: mean tangential force magnitude |t| of the bin's contacts (NaN if empty)
struct OrientationHistograms {
  std::vector<double> normals, mean_fn, mean_ft;
};
OrientationHistograms histograms(const SphereBins& bins, const BinSums& s);

// Binned Eqs. 29-35: per-bin mean fn and mean t (vector), then
//   f0 = (1/4pi) sum_g fn_g dOmega_g,  F^n = (1/4pi) sum_g fn_g int_g n n dOmega,
//   F^t_ij = (1/4pi) sum_g t_g,i int_g n_j dOmega,
// a^n, a^t as in finish_force_anisotropy. An empty bin takes fn = the mean over the covered
// solid angle and t = 0 (its weight is small: empty bins sit near the poles, where bins
// are smallest); their number is reported in empty_bins.
ForceAnisotropy binned_force_anisotropy(const SphereBins& bins, const BinSums& s);

}  // namespace grainlab::micromech
