#pragma once
// Incomplete LU factorisation without fill, ILU(0), of I - gamma J on the Jacobian's own
// 7-point pattern: SPGMR's preconditioner. On this stencil it captures the whole coupling
// of each cell to its neighbours, which Jacobi drops; gamma c_v / h^2 reaches 10^4 in the
// stiff regime, where Jacobi leaves GMRES with the Laplacian's full condition number.
#include <vector>

#include "darcy_system.hpp"

namespace grainlab::fluid {

class Ilu0 {
 public:
  // Factor I - gamma J (J on pattern p). Returns false on a zero pivot.
  bool factor(const CsrPattern& p, const std::vector<double>& J, double gamma);
  // z = (L U)^-1 r.
  void solve(const double* r, double* z) const;

 private:
  const CsrPattern* p_ = nullptr;
  std::vector<double> lu_;
  std::vector<std::int64_t> where_;
};

}  // namespace grainlab::fluid
