// The particle-cell table (particle_cells.hpp): per particle its cells and weights, and the
// transpose by cell in particle order (docs/mesh.md "Solid volume fraction", "Threads").
#include "grainlab/mesh/particle_cells.hpp"

#include <numbers>
#include <string>

#include "grainlab/errors.hpp"
#include "grainlab/mesh/interpolate.hpp"
#include "grainlab/mesh/sphere_box.hpp"
#include "sphere_grid.hpp"

namespace grainlab::mesh {

namespace {

double sphere_volume(double r) { return 4.0 / 3.0 * std::numbers::pi * r * r * r; }

void check_sizes(const Spheres& s) {
  if (s.y.size() != s.size() || s.z.size() != s.size() || s.radius.size() != s.size())
    throw InputError("mesh: particle arrays of different lengths (x " + std::to_string(s.size()) +
                     ", y " + std::to_string(s.y.size()) + ", z " + std::to_string(s.z.size()) +
                     ", radius " + std::to_string(s.radius.size()) + "); pass one value per particle");
}

// Cell ranges per axis that the bounding box of sphere p touches.
std::array<std::array<int, 2>, 3> bbox_cells(const StructuredMesh& m, const Vec3& c, double r) {
  std::array<std::array<int, 2>, 3> s;
  for (int a = 0; a < 3; ++a) s[a] = m.span(a, c[a] - r, c[a] + r);
  return s;
}

std::size_t entries_of(const StructuredMesh& m, const Spheres& s, Weights method, std::size_t p) {
  if (method == Weights::Centroid) return 1;
  if (method == Weights::Trilinear) return 8;
  const auto b = bbox_cells(m, {s.x[p], s.y[p], s.z[p]}, s.radius[p] > 0 ? s.radius[p] : 0.0);
  return std::size_t(b[0][1] - b[0][0] + 1) * std::size_t(b[1][1] - b[1][0] + 1) *
         std::size_t(b[2][1] - b[2][0] + 1);
}

void fill_exact(const StructuredMesh& m, const Spheres& s, std::size_t p, ParticleCells& t) {
  const Vec3 c{s.x[p], s.y[p], s.z[p]};
  const double r = s.radius[p] > 0 ? s.radius[p] : 0.0;
  const auto b = bbox_cells(m, c, r);
  // All the sphere's cells at once: the ball's cuts at the footprint's nodes are shared by
  // the cells around them (sphere_grid.hpp).
  const std::size_t e0 = t.first[p];
  std::size_t e = e0;
  double inside = 0;
  if (r > 0) {
    std::array<std::span<const double>, 3> nodes;
    for (int a = 0; a < 3; ++a)
      nodes[a] = std::span<const double>(m.nodes(a)).subspan(b[a][0], b[a][1] - b[a][0] + 2);
    detail::sphere_grid_volumes(c, r, nodes, std::span<double>(t.volume).subspan(e0, t.first[p + 1] - e0));
  }
  for (int k = b[2][0]; k <= b[2][1]; ++k)
    for (int j = b[1][0]; j <= b[1][1]; ++j)
      for (int i = b[0][0]; i <= b[0][1]; ++i, ++e) {
        t.cell[e] = m.index(i, j, k);
        inside += t.volume[e];
      }
  t.inside[p] = inside;
  // The clipped part from the whole box, independently of the pieces: inside + clipped
  // = V_p then checks the pieces (tests/mesh). A sphere inside the box clips exactly 0.
  t.clipped[p] = sphere_volume(r) - sphere_box_volume(c, r, m.box().lo, m.box().hi);
  if (inside > 0) {
    for (std::size_t q = t.first[p]; q < e; ++q) t.weight[q] = t.volume[q] / inside;
  } else {  // wholly beyond a wall (or r = 0): keep its force in its centre's boundary cell
    const std::size_t home = m.locate(c);
    for (std::size_t q = t.first[p]; q < e; ++q) t.weight[q] = 0;
    for (std::size_t q = t.first[p]; q < e; ++q)
      if (t.cell[q] == home) {
        t.weight[q] = 1;
        break;
      }
  }
}

}  // namespace

Spheres spheres_of(const Particles& p) { return {p.x, p.y, p.z, p.radius}; }

std::size_t locate(const StructuredMesh& m, std::span<const double> x, std::span<const double> y,
                   std::span<const double> z, std::span<std::size_t> cell) {
  if (y.size() != x.size() || z.size() != x.size() || cell.size() != x.size())
    throw InputError("mesh locate: x, y, z and the cell output need one value per particle (" +
                     std::to_string(x.size()) + ", " + std::to_string(y.size()) + ", " +
                     std::to_string(z.size()) + ", " + std::to_string(cell.size()) + " given)");
  const std::ptrdiff_t n = std::ptrdiff_t(x.size());
  std::size_t outside = 0;
#pragma omp parallel for schedule(static) reduction(+ : outside)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    bool in = true;
    cell[i] = m.locate({x[i], y[i], z[i]}, &in);
    outside += !in;
  }
  return outside;
}

double ParticleCells::clipped_total() const {
  double s = 0;
  for (double v : clipped) s += v;
  return s;
}

ParticleCells particle_cells(const StructuredMesh& m, const Spheres& s, Weights method) {
  ParticleCells t;
  particle_cells(m, s, method, t);
  return t;
}

void particle_cells(const StructuredMesh& m, const Spheres& s, Weights method, ParticleCells& t) {
  check_sizes(s);
  const std::size_t np = s.size();
  const std::ptrdiff_t n = std::ptrdiff_t(np);
  t.method = method;
  t.first.assign(np + 1, 0);
  // Counts, then their prefix sum (serial: O(N)), then every particle fills its own slots.
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t p = 0; p < n; ++p) t.first[p + 1] = entries_of(m, s, method, std::size_t(p));
  for (std::size_t p = 0; p < np; ++p) t.first[p + 1] += t.first[p];
  const std::size_t ne = t.first[np];
  t.cell.resize(ne);
  t.owner.resize(ne);
  t.volume.assign(ne, 0.0);
  t.weight.resize(ne);
  t.inside.assign(np, 0.0);
  t.clipped.assign(np, 0.0);
  // Exact overlaps cost different times per particle (more cells and node pairs for a
  // large sphere): dynamic chunks balance them without changing any result.
#pragma omp parallel for schedule(dynamic, 64)
  for (std::ptrdiff_t pi = 0; pi < n; ++pi) {
    const std::size_t p = std::size_t(pi), e = t.first[p];
    const double r = s.radius[p] > 0 ? s.radius[p] : 0.0;
    for (std::size_t q = e; q < t.first[p + 1]; ++q) t.owner[q] = p;
    if (method == Weights::Exact) {
      fill_exact(m, s, p, t);
    } else if (method == Weights::Centroid) {
      t.cell[e] = m.locate({s.x[p], s.y[p], s.z[p]});
      t.volume[e] = t.inside[p] = sphere_volume(r);
      t.weight[e] = 1;
    } else {
      const Stencil st = trilinear(m, {s.x[p], s.y[p], s.z[p]});
      for (int k = 0; k < 8; ++k) {
        t.cell[e + k] = st.cell[k];
        t.weight[e + k] = st.weight[k];
      }
    }
  }
  // Transpose by cell, stable (counting sort in particle order): the fixed order of every
  // per-cell sum, whatever the thread count.
  const std::size_t nc = m.cells();
  t.cell_first.assign(nc + 1, 0);
  for (std::size_t e = 0; e < ne; ++e) ++t.cell_first[t.cell[e] + 1];
  for (std::size_t c = 0; c < nc; ++c) t.cell_first[c + 1] += t.cell_first[c];
  t.by_cell.resize(ne);
  std::vector<std::size_t> next(t.cell_first.begin(), t.cell_first.end() - 1);
  for (std::size_t e = 0; e < ne; ++e) t.by_cell[next[t.cell[e]]++] = e;
}

}  // namespace grainlab::mesh
