// The structured mesh between the walls and its space-conserving motion (Eq. 19,
// docs/mesh.md "Moving mesh").
#include "grainlab/mesh/structured_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "grainlab/errors.hpp"

namespace grainlab::mesh {

namespace {

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.9g", v);
  return b;
}

void check_box(const Box& b, const std::string& who) {
  for (int a = 0; a < 3; ++a)
    if (!(std::isfinite(b.lo[a]) && std::isfinite(b.hi[a]) && b.hi[a] > b.lo[a]))
      throw InputError(who + ": the mesh box on axis " + "xyz"[a] + " is [" + num(b.lo[a]) + ", " +
                       num(b.hi[a]) + "] m; it needs hi > lo (walls crossed or not placed?)");
}

}  // namespace

Box box_of(const Walls& w, const std::string& who) {
  if (!w.cell.present)
    throw InputError(who + ": the CFD mesh spans a cuboid cell, and the scene has none; give "
                     "the scene a six-wall cell (e.g. a \"cell\" with lower and upper walls on "
                     "x, y and z)");
  Box b;
  for (int a = 0; a < 3; ++a) {
    for (int side = 0; side < 2; ++side)
      if (w.cell.index[a][side] < 0 || w.cell.index[a][side] >= int(w.size()))
        throw InputError(who + ": the scene's cell has no " + (side ? "upper" : "lower") +
                         " wall on axis " + "xyz"[a] + "; the CFD mesh needs all six walls");
    b.lo[a] = w.lo(a);
    b.hi[a] = w.hi(a);
  }
  check_box(b, who);
  return b;
}

StructuredMesh::StructuredMesh(const Index3& n, const Box& box, const std::string& who)
    : who_(who), n_(n), box_(box) {
  for (int a = 0; a < 3; ++a)
    if (n[a] < 1 || n[a] > (1 << 20))
      throw InputError(who + ": " + std::to_string(n[a]) + " cells on axis " + "xyz"[a] +
                       "; give between 1 and 2^20 cells per axis (the paper uses 16)");
  check_box(box, who);
  const std::size_t cells = std::size_t(n[0]) * std::size_t(n[1]) * std::size_t(n[2]);
  volume_.resize(cells);
  for (int a = 0; a < 3; ++a) {
    Index3 m = n;
    m[a] += 1;
    const std::size_t f = std::size_t(m[0]) * std::size_t(m[1]) * std::size_t(m[2]);
    area_[a].resize(f);
    swept_[a].assign(f, 0.0);
  }
  build_geometry();
  old_volume_ = volume_;
  mean_area_ = area_;  // no move yet
}

StructuredMesh StructuredMesh::between_walls(const Index3& n, const Walls& w, const std::string& who) {
  return StructuredMesh(n, box_of(w, who), who);
}

void StructuredMesh::build_geometry() {
  for (int a = 0; a < 3; ++a) {
    const int m = n_[a];
    const double lo = box_.lo[a], len = box_.hi[a] - box_.lo[a];
    // Node i keeps the fraction i / n of the extent: Eq. 19 composed over any number of
    // moves, without the drift that applying the map to the previous nodes accumulates.
    nodes_[a].resize(std::size_t(m) + 1);
    for (int i = 0; i <= m; ++i) nodes_[a][i] = lo + len * (double(i) / double(m));
    nodes_[a][0] = box_.lo[a];
    nodes_[a][m] = box_.hi[a];
    centres_[a].resize(std::size_t(m));
    for (int i = 0; i < m; ++i) centres_[a][i] = 0.5 * (nodes_[a][i] + nodes_[a][i + 1]);
  }
  auto h = [&](int a, int i) { return nodes_[a][i + 1] - nodes_[a][i]; };
  for (int k = 0; k < n_[2]; ++k)
    for (int j = 0; j < n_[1]; ++j)
      for (int i = 0; i < n_[0]; ++i) volume_[index(i, j, k)] = h(0, i) * h(1, j) * h(2, k);
  for (int a = 0; a < 3; ++a) {
    const int p = (a + 1) % 3, q = (a + 2) % 3;
    Index3 m = n_;
    m[a] += 1;
    for (int k = 0; k < m[2]; ++k)
      for (int j = 0; j < m[1]; ++j)
        for (int i = 0; i < m[0]; ++i) {
          const Index3 ijk{i, j, k};
          area_[a][face_index(a, i, j, k)] = h(p, ijk[p]) * h(q, ijk[q]);
        }
  }
}

void StructuredMesh::move_to(const Box& box) {
  check_box(box, who_);
  const std::array<std::vector<double>, 3> old = nodes_;
  old_volume_ = volume_;
  box_ = box;
  build_geometry();
  // Face of axis a at node position x moving to x': with linear node motion in time, the
  // face's transverse sides h_p(t), h_q(t) are linear in t, so the swept volume
  //     (x' - x) int_0^1 h_p(t) h_q(t) dt = dx (h_p h_q + (h_p dh_q + dh_p h_q) / 2 + dh_p dh_q / 3)
  // is the exact integral of the mesh-velocity flux. Summed over a cell's six faces it is
  // exactly hx' hy' hz' - hx hy hz (the space conservation law; docs/mesh.md).
  auto h0 = [&](int a, int i) { return old[a][i + 1] - old[a][i]; };
  auto h1 = [&](int a, int i) { return nodes_[a][i + 1] - nodes_[a][i]; };
  for (int a = 0; a < 3; ++a) {
    const int p = (a + 1) % 3, q = (a + 2) % 3;
    Index3 m = n_;
    m[a] += 1;
    for (int k = 0; k < m[2]; ++k)
      for (int j = 0; j < m[1]; ++j)
        for (int i = 0; i < m[0]; ++i) {
          const Index3 ijk{i, j, k};
          const double dx = nodes_[a][ijk[a]] - old[a][ijk[a]];
          const double hp = h0(p, ijk[p]), hq = h0(q, ijk[q]);
          const double dp = h1(p, ijk[p]) - hp, dq = h1(q, ijk[q]) - hq;
          const double mean = hp * hq + 0.5 * (hp * dq + dp * hq) + dp * dq / 3;
          mean_area_[a][face_index(a, i, j, k)] = mean;
          swept_[a][face_index(a, i, j, k)] = dx * mean;
        }
  }
}

Index3 StructuredMesh::ijk(std::size_t c) const {
  const int i = int(c % std::size_t(n_[0]));
  const std::size_t jk = c / std::size_t(n_[0]);
  return {i, int(jk % std::size_t(n_[1])), int(jk / std::size_t(n_[1]))};
}

Vec3 StructuredMesh::centre(std::size_t c) const {
  const Index3 t = ijk(c);
  return {centres_[0][t[0]], centres_[1][t[1]], centres_[2][t[2]]};
}

std::size_t StructuredMesh::face_index(int axis, int i, int j, int k) const {
  Index3 m = n_;
  m[axis] += 1;
  return std::size_t(i) + std::size_t(m[0]) * (std::size_t(j) + std::size_t(m[1]) * std::size_t(k));
}

int StructuredMesh::locate_axis(int axis, double x) const {
  const std::vector<double>& nd = nodes_[axis];
  const int m = n_[axis];
  const double t = (x - nd[0]) / (nd[m] - nd[0]) * m;
  int i = t > 0 ? (t < m ? int(t) : m - 1) : 0;  // also NaN -> 0
  // The division may round across a node: settle against the stored nodes.
  while (i > 0 && x < nd[i]) --i;
  while (i < m - 1 && x >= nd[i + 1]) ++i;
  return i;
}

std::array<int, 2> StructuredMesh::span(int axis, double a, double b) const {
  return {locate_axis(axis, a), locate_axis(axis, b)};
}

std::size_t StructuredMesh::locate(const Vec3& p, bool* inside) const {
  if (inside) {
    bool in = true;
    for (int a = 0; a < 3; ++a) in = in && p[a] >= box_.lo[a] && p[a] <= box_.hi[a];
    *inside = in;
  }
  return index(locate_axis(0, p[0]), locate_axis(1, p[1]), locate_axis(2, p[2]));
}

}  // namespace grainlab::mesh
