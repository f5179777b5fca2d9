#include "nested_dissection.hpp"

namespace grainlab::fluid {
namespace {

void dissect(const mesh::StructuredMesh& m, mesh::Index3 lo, mesh::Index3 hi, std::vector<std::int64_t>& out) {
  int a = 0;
  for (int d = 1; d < 3; ++d)
    if (hi[d] - lo[d] > hi[a] - lo[a]) a = d;
  const long cells = long(hi[0] - lo[0]) * (hi[1] - lo[1]) * (hi[2] - lo[2]);
  if (cells <= 0) return;
  if (hi[a] - lo[a] < 3 || cells <= 8) {  // too thin to split: natural order
    for (int k = lo[2]; k < hi[2]; ++k)
      for (int j = lo[1]; j < hi[1]; ++j)
        for (int i = lo[0]; i < hi[0]; ++i) out.push_back(std::int64_t(m.index(i, j, k)));
    return;
  }
  const int mid = (lo[a] + hi[a]) / 2;
  mesh::Index3 h1 = hi, l2 = lo, sl = lo, sh = hi;
  h1[a] = mid, l2[a] = mid + 1, sl[a] = mid, sh[a] = mid + 1;
  dissect(m, lo, h1, out);
  dissect(m, l2, hi, out);
  dissect(m, sl, sh, out);  // the separator: thin along a, so taken in natural order
}

}  // namespace

std::vector<std::int64_t> nested_dissection(const mesh::StructuredMesh& m) {
  std::vector<std::int64_t> out;
  out.reserve(m.cells());
  dissect(m, {0, 0, 0}, m.n(), out);
  return out;
}

}  // namespace grainlab::fluid
