// ILU(0) (Saad, Iterative Methods for Sparse Linear Systems, Algorithm 10.4, IKJ order).
#include "ilu0.hpp"

#include <cmath>

namespace grainlab::fluid {

bool Ilu0::factor(const CsrPattern& p, const std::vector<double>& J, double gamma) {
  p_ = &p;
  const std::size_t n = p.n();
  lu_.resize(p.nnz());
  for (std::size_t q = 0; q < p.nnz(); ++q) lu_[q] = -gamma * J[q];
  for (std::size_t i = 0; i < n; ++i) lu_[std::size_t(p.diag[i])] += 1.0;
  where_.assign(n, -1);
  for (std::size_t i = 0; i < n; ++i) {
    for (auto q = p.row[i]; q < p.row[i + 1]; ++q) where_[std::size_t(p.col[std::size_t(q)])] = q;
    for (auto q = p.row[i]; q < p.diag[i]; ++q) {
      const std::size_t k = std::size_t(p.col[std::size_t(q)]);
      const double l = lu_[std::size_t(q)] /= lu_[std::size_t(p.diag[k])];
      for (auto r = p.diag[k] + 1; r < p.row[k + 1]; ++r) {
        const auto w = where_[std::size_t(p.col[std::size_t(r)])];
        if (w >= 0) lu_[std::size_t(w)] -= l * lu_[std::size_t(r)];
      }
    }
    for (auto q = p.row[i]; q < p.row[i + 1]; ++q) where_[std::size_t(p.col[std::size_t(q)])] = -1;
    const double d = lu_[std::size_t(p.diag[i])];
    if (!(std::abs(d) > 0) || !std::isfinite(d)) return false;
  }
  return true;
}

void Ilu0::solve(const double* r, double* z) const {
  const CsrPattern& p = *p_;
  const std::size_t n = p.n();
  for (std::size_t i = 0; i < n; ++i) {  // L (unit diagonal)
    double s = r[i];
    for (auto q = p.row[i]; q < p.diag[i]; ++q) s -= lu_[std::size_t(q)] * z[p.col[std::size_t(q)]];
    z[i] = s;
  }
  for (std::size_t i = n; i-- > 0;) {  // U
    double s = z[i];
    for (auto q = p.diag[i] + 1; q < p.row[i + 1]; ++q) s -= lu_[std::size_t(q)] * z[p.col[std::size_t(q)]];
    z[i] = s / lu_[std::size_t(p.diag[i])];
  }
}

}  // namespace grainlab::fluid
