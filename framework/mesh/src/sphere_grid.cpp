// Per sphere: the half-space cuts of the unit ball at the footprint's nodes, once, then
// every cell by expanding its box into them (sphere_grid.hpp, docs/mesh.md "Solid volume
// fraction"). The cost is in the arctangents of the node pairs (ball_edge); the corners
// reuse them, and a cell is a signed sum of at most 27 table entries.
#include "sphere_grid.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <span>
#include <vector>

#include "ball_halfspaces.hpp"

namespace grainlab::mesh::detail {

namespace {

// One axis of the footprint, in units of r about the centre. Per axis the indicator of a
// cell's interval [X_lo, X_hi] is, with H(t) = {x > t} mirrored to t = |X| >= 0:
//   X_lo >= 0: H(t_lo) - H(t_hi);   X_hi <= 0: H(t_hi) - H(t_lo);   else 1 - H(t_lo) - H(t_hi),
// and H of a node at or beyond the sphere (t >= 1) is empty. The product over the three
// axes, expanded, is a sum of ball cuts by 0..3 half-spaces at the nodes: a table lookup.
struct Axis {
  std::vector<double> t;  // the nodes inside the sphere's extent (|X| < 1; contiguous)
  struct Cell {
    double coef[3];  // of 1, H(t_lo), H(t_hi)
    int index[3];    // table index: 0 for 1, 1 + the node's place in t
    double near, far, width;
  };
  std::vector<Cell> cells;

  void build(std::span<const double> nodes, double c, double r) {
    const std::size_t n = nodes.size();
    t.clear();
    cells.resize(n - 1);
    int prev_index = 0;
    double prev_x = 0;
    for (std::size_t k = 0; k < n; ++k) {
      const double x = (nodes[k] - c) / r;
      int index = 0;
      if (std::abs(x) < 1) {
        t.push_back(std::abs(x));
        index = int(t.size());
      }
      if (k > 0) {
        Cell& cell = cells[k - 1];
        const double lo = prev_x, hi = x;
        double one = 0, clo, chi;
        if (lo >= 0) {
          clo = 1, chi = -1;
        } else if (hi <= 0) {
          clo = -1, chi = 1;
        } else {
          one = 1, clo = -1, chi = -1;
        }
        cell.coef[0] = one;
        cell.coef[1] = prev_index ? clo : 0.0;
        cell.coef[2] = index ? chi : 0.0;
        cell.index[0] = 0;
        cell.index[1] = prev_index;
        cell.index[2] = index;
        cell.near = lo > 0 ? lo : (hi < 0 ? -hi : 0.0);
        cell.far = std::max(-lo, hi);
        cell.width = nodes[k] - nodes[k - 1];
      }
      prev_index = index;
      prev_x = x;
    }
  }
};

struct Scratch {
  Axis axis[3];
  std::vector<Edge> xy, xz, yz;
  std::vector<double> table;  // (nx + 1) x (ny + 1) x (nz + 1), index 0 per axis = no cut
  std::vector<double> by_x, by_xy;  // the table with x, then x and y, expanded over the cells
};

// table(p, q, s): the unit ball cut by the half-spaces of x-node p, y-node q, z-node s
// (index 0: no cut along that axis).
void fill_table(Scratch& w) {
  const auto &tx = w.axis[0].t, &ty = w.axis[1].t, &tz = w.axis[2].t;
  const std::size_t nx = tx.size(), ny = ty.size(), nz = tz.size();
  const std::size_t sx = 1, sy = nx + 1, sz = (nx + 1) * (ny + 1);
  w.table.assign(sz * (nz + 1), 0.0);
  double* T = w.table.data();
  T[0] = 4.0 / 3.0 * std::numbers::pi;
  for (std::size_t p = 0; p < nx; ++p) T[(p + 1) * sx] = ball_cut1(tx[p]);
  for (std::size_t q = 0; q < ny; ++q) T[(q + 1) * sy] = ball_cut1(ty[q]);
  for (std::size_t s = 0; s < nz; ++s) T[(s + 1) * sz] = ball_cut1(tz[s]);
  auto edges = [](const std::vector<double>& u, const std::vector<double>& v, std::vector<Edge>& e) {
    e.resize(u.size() * v.size());
    for (std::size_t j = 0; j < v.size(); ++j)
      for (std::size_t i = 0; i < u.size(); ++i) e[i + u.size() * j] = ball_edge(u[i], v[j]);
  };
  edges(tx, ty, w.xy);
  edges(tx, tz, w.xz);
  edges(ty, tz, w.yz);
  for (std::size_t q = 0; q < ny; ++q)
    for (std::size_t p = 0; p < nx; ++p) T[(p + 1) * sx + (q + 1) * sy] = ball_cut2(w.xy[p + nx * q]);
  for (std::size_t s = 0; s < nz; ++s)
    for (std::size_t p = 0; p < nx; ++p) T[(p + 1) * sx + (s + 1) * sz] = ball_cut2(w.xz[p + nx * s]);
  for (std::size_t s = 0; s < nz; ++s)
    for (std::size_t q = 0; q < ny; ++q) T[(q + 1) * sy + (s + 1) * sz] = ball_cut2(w.yz[q + ny * s]);
  for (std::size_t s = 0; s < nz; ++s)
    for (std::size_t q = 0; q < ny; ++q)
      for (std::size_t p = 0; p < nx; ++p) {
        const Edge& xy = w.xy[p + nx * q];
        if (!xy.meets) continue;
        T[(p + 1) * sx + (q + 1) * sy + (s + 1) * sz] =
            ball_cut3(xy, w.xz[p + nx * s], w.yz[q + ny * s]);
      }
}

}  // namespace

void sphere_grid_volumes(const std::array<double, 3>& c, double r,
                         const std::array<std::span<const double>, 3>& nodes, std::span<double> out) {
  thread_local Scratch w;
  for (int a = 0; a < 3; ++a) w.axis[a].build(nodes[a], c[a], r);
  fill_table(w);
  const auto &X = w.axis[0].cells, &Y = w.axis[1].cells, &Z = w.axis[2].cells;
  const std::size_t mx = X.size(), my = Y.size(), mz = Z.size();
  const std::size_t px = w.axis[0].t.size() + 1, py = w.axis[1].t.size() + 1;
  const std::size_t pz = w.axis[2].t.size() + 1;
  // The expansion, one axis at a time (sum factorisation, no branches: a coefficient of a
  // node beyond the sphere is 0 and its table index 0): x cells over the table, then y,
  // then z.
  w.by_x.resize(mx * py * pz);
  w.by_xy.resize(mx * my * pz);
  const double* T = w.table.data();
  for (std::size_t qs = 0; qs < py * pz; ++qs)
    for (std::size_t i = 0; i < mx; ++i) {
      const Axis::Cell& x = X[i];
      const double* t = T + px * qs;
      w.by_x[i + mx * qs] = x.coef[0] * t[x.index[0]] + x.coef[1] * t[x.index[1]] + x.coef[2] * t[x.index[2]];
    }
  for (std::size_t s = 0; s < pz; ++s)
    for (std::size_t j = 0; j < my; ++j) {
      const Axis::Cell& y = Y[j];
      for (std::size_t i = 0; i < mx; ++i) {
        const double* a = w.by_x.data() + i + mx * py * s;
        w.by_xy[i + mx * (j + my * s)] = y.coef[0] * a[mx * y.index[0]] + y.coef[1] * a[mx * y.index[1]] +
                                          y.coef[2] * a[mx * y.index[2]];
      }
    }
  const double r3 = r * r * r;
  std::size_t e = 0;
  for (std::size_t k = 0; k < mz; ++k) {
    const Axis::Cell& z = Z[k];
    for (std::size_t j = 0; j < my; ++j) {
      const Axis::Cell& y = Y[j];
      for (std::size_t i = 0; i < mx; ++i, ++e) {
        const Axis::Cell& x = X[i];
        const double box = x.width * y.width * z.width;
        if (x.near * x.near + y.near * y.near + z.near * z.near >= 1) {
          out[e] = 0;  // beyond the sphere: exactly nothing
          continue;
        }
        if (x.far * x.far + y.far * y.far + z.far * z.far <= 1) {
          out[e] = box;  // inside the sphere: exactly the cell
          continue;
        }
        const double* b = w.by_xy.data() + i + mx * j;
        const double sum = z.coef[0] * b[mx * my * z.index[0]] + z.coef[1] * b[mx * my * z.index[1]] +
                           z.coef[2] * b[mx * my * z.index[2]];
        // The true value lies in [0, box]; round-off of the sphere's volume may not.
        out[e] = std::clamp(sum * r3, 0.0, box);
      }
    }
  }
}

}  // namespace grainlab::mesh::detail
