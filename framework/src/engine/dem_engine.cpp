#include "grainlab/dem_engine.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>

#include "contact_store.hpp"
#include "grainlab/errors.hpp"

namespace grainlab {

using detail::ContactStore;

namespace {

std::uint64_t pair_key(std::int64_t a, std::int64_t b) {
  return (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint64_t>(b);
}

// History of the touching pairs before a rebuild, sorted by key for binary search.
struct SavedHistory {
  std::vector<std::uint64_t> keys;
  std::vector<std::vector<double>> cols;  // [column][saved pair]

  void save(const ContactStore& s) {
    std::vector<std::size_t> idx;
    for (std::size_t k = 0; k < s.size(); ++k)
      if (s.overlap[k] > 0) idx.push_back(k);
    std::sort(idx.begin(), idx.end(), [&](auto a, auto b) { return s.key[a] < s.key[b]; });
    keys.resize(idx.size());
    cols.assign(s.history.size(), std::vector<double>(idx.size()));
    for (std::size_t q = 0; q < idx.size(); ++q) {
      keys[q] = s.key[idx[q]];
      for (std::size_t c = 0; c < cols.size(); ++c) cols[c][q] = s.history[c][idx[q]];
    }
  }
  void restore(ContactStore& s) const {
    if (keys.empty() || s.history.empty()) return;
    const std::size_t ncol = std::min(cols.size(), s.history.size());
#pragma omp parallel for schedule(static)
    for (std::size_t k = 0; k < s.size(); ++k) {
      auto it = std::lower_bound(keys.begin(), keys.end(), s.key[k]);
      if (it == keys.end() || *it != s.key[k]) continue;
      const std::size_t q = static_cast<std::size_t>(it - keys.begin());
      for (std::size_t c = 0; c < ncol; ++c) s.history[c][k] = cols[c][q];
      s.touch[k] = 1;  // carries history: released by the next geometry pass if apart
    }
  }
};

}  // namespace

struct DemEngine::Impl {
  SimState& s;
  EngineOptions opt;
  EngineStats stats;
  std::vector<ContactModel*> models;
  std::vector<std::size_t> history_base;
  std::vector<std::string> history_names;  // column names, for carrying over between stages
  std::size_t history_columns = 0;

  ContactStore pp, pw;
  // Gather index: pairs where a particle is i are contiguous (built per particle);
  // pairs where it is j are listed in a CSR.
  std::vector<std::uint32_t> pp_start, pj_start, pj_list, pw_start;
  std::vector<double> x0, y0, z0;  // positions at the last build
  bool need_build = true;
  std::int64_t builds_since_sort = 0;
  double max_disp = 0;  // largest particle displacement since the last build
  double rmax = 0, rmin = 0;

  Impl(SimState& st, EngineOptions o) : s(st), opt(o) {}

  // ---------------------------------------------------------------- neighbour list
  void build() {
    Particles& P = s.particles;
    const std::size_t n = P.size();
    rmax = 0; rmin = std::numeric_limits<double>::infinity();
    for (std::size_t a = 0; a < n; ++a) {
      rmax = std::max(rmax, P.radius[a]);
      rmin = std::min(rmin, P.radius[a]);
      if (P.id[a] < 0 || P.id[a] >= (std::int64_t(1) << 32))
        throw InputError("particle id " + std::to_string(P.id[a]) + " outside [0, 2^32)");
    }
    if (opt.skin <= 0) opt.skin = n ? 0.2 * rmin : 1e-4;  // 0.1 x smallest diameter
    s.skin = opt.skin;

    SavedHistory saved_pp, saved_pw;
    saved_pp.save(pp);
    saved_pw.save(pw);

    if (n == 0) {
      pp.resize(0, history_columns); pw.resize(0, history_columns);
      packed.clear();
      pp_start.assign(1, 0); pj_start.assign(1, 0); pj_list.clear(); pw_start.assign(1, 0);
      need_build = false;
      return;
    }

    // Linked cells over the particles' bounding box.
    double lo[3] = {P.x[0], P.y[0], P.z[0]}, hi[3] = {P.x[0], P.y[0], P.z[0]};
    for (std::size_t a = 0; a < n; ++a) {
      const double p[3] = {P.x[a], P.y[a], P.z[a]};
      for (int d = 0; d < 3; ++d) { lo[d] = std::min(lo[d], p[d]); hi[d] = std::max(hi[d], p[d]); }
    }
    double cell = 2 * rmax + opt.skin;
    long dims[3];
    for (;;) {
      long total = 1;
      for (int d = 0; d < 3; ++d) {
        dims[d] = std::max(1L, static_cast<long>((hi[d] - lo[d]) / cell) + 1);
        total *= dims[d];
      }
      if (total <= 8 * static_cast<long>(n) + 64) break;
      cell *= 1.5;  // sparse scene (a few particles far apart): coarser cells
    }
    const long ncell = dims[0] * dims[1] * dims[2];
    auto cell_of = [&](std::size_t a) {
      long c[3];
      const double p[3] = {P.x[a], P.y[a], P.z[a]};
      for (int d = 0; d < 3; ++d)
        c[d] = std::clamp(static_cast<long>((p[d] - lo[d]) / cell), 0L, dims[d] - 1);
      return (c[2] * dims[1] + c[1]) * dims[0] + c[0];
    };
    std::vector<long> pc(n);
    for (std::size_t a = 0; a < n; ++a) pc[a] = cell_of(a);

    // Spatial sort: particles in cell order, for cache locality of the pair loops.
    if (opt.sort_every > 0 && (builds_since_sort >= opt.sort_every || stats.rebuilds == 0)) {
      std::vector<std::uint32_t> order(n);
      std::iota(order.begin(), order.end(), 0u);
      std::stable_sort(order.begin(), order.end(), [&](auto a, auto b) { return pc[a] < pc[b]; });
      P.permute(order);
      std::vector<long> pc2(n);
      for (std::size_t k = 0; k < n; ++k) pc2[k] = pc[order[k]];
      pc.swap(pc2);
      builds_since_sort = 0;
      ++stats.sorts;
    }
    ++builds_since_sort;

    std::vector<std::uint32_t> cstart(ncell + 1, 0), clist(n);
    for (std::size_t a = 0; a < n; ++a) ++cstart[pc[a] + 1];
    for (long c = 0; c < ncell; ++c) cstart[c + 1] += cstart[c];
    {
      std::vector<std::uint32_t> fill(cstart.begin(), cstart.end() - 1);
      for (std::size_t a = 0; a < n; ++a) clist[fill[pc[a]]++] = static_cast<std::uint32_t>(a);
    }

    // Candidate pairs: two passes (count, fill) so the order is independent of threads.
    const double skin = opt.skin;
    auto for_neighbours = [&](std::size_t a, auto&& fn) {
      const long c = pc[a];
      const long cx = c % dims[0], cy = (c / dims[0]) % dims[1], cz = c / (dims[0] * dims[1]);
      for (long dz = -1; dz <= 1; ++dz) {
        const long z = cz + dz;
        if (z < 0 || z >= dims[2]) continue;
        for (long dy = -1; dy <= 1; ++dy) {
          const long y = cy + dy;
          if (y < 0 || y >= dims[1]) continue;
          for (long dx = -1; dx <= 1; ++dx) {
            const long x = cx + dx;
            if (x < 0 || x >= dims[0]) continue;
            const long cc = (z * dims[1] + y) * dims[0] + x;
            for (std::uint32_t q = cstart[cc]; q < cstart[cc + 1]; ++q) {
              const std::uint32_t b = clist[q];
              if (P.id[b] <= P.id[a]) continue;  // half list by global id
              const double ex = P.x[a] - P.x[b], ey = P.y[a] - P.y[b], ez = P.z[a] - P.z[b];
              const double cut = P.radius[a] + P.radius[b] + skin;
              if (ex * ex + ey * ey + ez * ez < cut * cut) fn(b);
            }
          }
        }
      }
    };
    std::vector<std::uint32_t> count(n + 1, 0);
#pragma omp parallel for schedule(dynamic, 256)
    for (std::size_t a = 0; a < n; ++a) {
      std::uint32_t c = 0;
      for_neighbours(a, [&](std::uint32_t) { ++c; });
      count[a + 1] = c;
    }
    pp_start.assign(n + 1, 0);
    for (std::size_t a = 0; a < n; ++a) pp_start[a + 1] = pp_start[a] + count[a + 1];
    const std::size_t npairs = pp_start[n];
    pp.resize(npairs, history_columns);
    const std::size_t nmat = s.materials.size() ? s.materials.size() : 1;
#pragma omp parallel for schedule(dynamic, 256)
    for (std::size_t a = 0; a < n; ++a) {
      std::size_t k = pp_start[a];
      for_neighbours(a, [&](std::uint32_t b) {
        // Within one particle, order the partners by index for locality and determinism.
        pp.i[k] = static_cast<std::uint32_t>(a);
        pp.j[k] = b;
        ++k;
      });
      std::sort(pp.j.begin() + pp_start[a], pp.j.begin() + pp_start[a + 1]);
      for (std::size_t q = pp_start[a]; q < pp_start[a + 1]; ++q) {
        const std::uint32_t b = pp.j[q];
        pp.key[q] = pair_key(P.id[a], P.id[b]);
        pp.pair_type[q] = static_cast<std::uint16_t>(P.material[a] * nmat + P.material[b]);
      }
    }
    // CSR of pairs by their j particle (pair indices ascending: fixed gather order).
    pj_start.assign(n + 1, 0);
    for (std::size_t k = 0; k < npairs; ++k) ++pj_start[pp.j[k] + 1];
    for (std::size_t a = 0; a < n; ++a) pj_start[a + 1] += pj_start[a];
    pj_list.resize(npairs);
    {
      std::vector<std::uint32_t> fill(pj_start.begin(), pj_start.end() - 1);
      for (std::size_t k = 0; k < npairs; ++k) pj_list[fill[pp.j[k]]++] = static_cast<std::uint32_t>(k);
    }

    // Particle-wall candidates, grouped by particle.
    const auto& W = s.walls.list;
    pw_start.assign(n + 1, 0);
    for (std::size_t a = 0; a < n; ++a) {
      std::uint32_t c = 0;
      for (const auto& w : W) {
        const double d = w.n[0] * P.x[a] + w.n[1] * P.y[a] + w.n[2] * P.z[a] - w.offset;
        if (d < P.radius[a] + skin) ++c;
      }
      pw_start[a + 1] = pw_start[a] + c;
    }
    pw.resize(pw_start[n], history_columns);
    for (std::size_t a = 0; a < n; ++a) {
      std::size_t k = pw_start[a];
      for (std::size_t wi = 0; wi < W.size(); ++wi) {
        const auto& w = W[wi];
        const double d = w.n[0] * P.x[a] + w.n[1] * P.y[a] + w.n[2] * P.z[a] - w.offset;
        if (d < P.radius[a] + skin) {
          pw.i[k] = static_cast<std::uint32_t>(a);
          pw.j[k] = static_cast<std::uint32_t>(wi);
          pw.key[k] = pair_key(P.id[a], static_cast<std::int64_t>(wi));
          pw.pair_type[k] = static_cast<std::uint16_t>(P.material[a] * nmat + w.material);
          ++k;
        }
      }
    }

    saved_pp.restore(pp);
    saved_pw.restore(pw);
    packed.assign(npairs * kPack, 0.0);
    // restored pairs must count as touching for the next save only if they still are:
    // the next geometry pass sets overlap; mark restored history as live meanwhile.
    x0 = P.x; y0 = P.y; z0 = P.z;
    for (auto& w : s.walls.list) w.displacement_since_build = 0;
    max_disp = 0;
    need_build = false;
    ++stats.rebuilds;
    stats.pairs = npairs;
  }

  // ---------------------------------------------------------------- forces
  // Per-step packed copy of what the pair loop reads of each particle (position, radius,
  // velocity, mass, spin): a partner j then costs 1-2 cache lines instead of 13 arrays.
  static constexpr int kPart = 12;
  std::vector<double> pk;
  static constexpr int kPack = 9;
  std::vector<double> packed;  // per-pair loads, see pack_pair_loads()

  void pack_particles() {
    const Particles& P = s.particles;
    const std::size_t n = P.size();
    pk.resize(n * kPart);
    double* o = pk.data();
#pragma omp parallel for schedule(static)
    for (std::size_t a = 0; a < n; ++a) {
      double* q = o + a * kPart;
      q[0] = P.x[a]; q[1] = P.y[a]; q[2] = P.z[a]; q[3] = P.radius[a];
      q[4] = P.vx[a]; q[5] = P.vy[a]; q[6] = P.vz[a]; q[7] = P.mass[a];
      q[8] = P.wx[a]; q[9] = P.wy[a]; q[10] = P.wz[a]; q[11] = 0;
    }
  }

  void geometry() {
    const Particles& P = s.particles;
    pack_particles();
    const double* __restrict K = pk.data();
    const std::size_t np = pp.size();
    // Raw pointers: the stores below cannot alias the vectors' bookkeeping, so the
    // compiler keeps them in registers instead of reloading them every pair.
    const std::uint32_t* __restrict I = pp.i.data();
    const std::uint32_t* __restrict J = pp.j.data();
    std::uint8_t* __restrict T = pp.touch.data();
    double* __restrict OV = pp.overlap.data();
    double *__restrict NX = pp.nx.data(), *__restrict NY = pp.ny.data(), *__restrict NZ = pp.nz.data();
    double *__restrict RE = pp.reff.data(), *__restrict ME = pp.meff.data();
    double *__restrict VX = pp.vx.data(), *__restrict VY = pp.vy.data(), *__restrict VZ = pp.vz.data();
    double *__restrict WX = pp.wrx.data(), *__restrict WY = pp.wry.data(), *__restrict WZ = pp.wrz.data();
    double *__restrict FN = pp.fn.data(), *__restrict FX = pp.ftx.data(), *__restrict FY = pp.fty.data(),
           *__restrict FZ = pp.ftz.data(), *__restrict MX = pp.mx.data(), *__restrict MY = pp.my.data(),
           *__restrict MZ = pp.mz.data(), *__restrict KN = pp.kn.data();
    double* __restrict PK = packed.data();
    double worst = 0;
#pragma omp parallel for schedule(static) reduction(max : worst)
    for (std::size_t k = 0; k < np; ++k) {
      const double* A = K + std::size_t(I[k]) * kPart;
      const double* B = K + std::size_t(J[k]) * kPart;
      const double ex = A[0] - B[0], ey = A[1] - B[1], ez = A[2] - B[2];
      const double r2 = ex * ex + ey * ey + ez * ez;
      const double ra = A[3], rb = B[3];
      const double sum = ra + rb;
      if (r2 >= sum * sum) {
        // Not touching: only the (negative) overlap is meaningful; outputs are never read.
        OV[k] = -1.0;
        if (T[k]) {
          pp.release(k);
          for (int c = 0; c < kPack; ++c) PK[k * kPack + c] = 0.0;
        }
        continue;
      }
      T[k] = 1;
      FN[k] = FX[k] = FY[k] = FZ[k] = 0;
      MX[k] = MY[k] = MZ[k] = KN[k] = 0;
      const double r = std::sqrt(r2), inv = 1.0 / r;
      const double nx = ex * inv, ny = ey * inv, nz = ez * inv;
      const double ov = sum - r;
      worst = std::max(worst, ov / std::min(ra, rb));
      OV[k] = ov;
      NX[k] = nx; NY[k] = ny; NZ[k] = nz;
      RE[k] = ra * rb / sum;
      ME[k] = A[7] * B[7] / (A[7] + B[7]);
      // v_c = v_a - v_b - (R_a w_a + R_b w_b) x n
      const double cx = ra * A[8] + rb * B[8];
      const double cy = ra * A[9] + rb * B[9];
      const double cz = ra * A[10] + rb * B[10];
      VX[k] = A[4] - B[4] - (cy * nz - cz * ny);
      VY[k] = A[5] - B[5] - (cz * nx - cx * nz);
      VZ[k] = A[6] - B[6] - (cx * ny - cy * nx);
      WX[k] = A[8] - B[8];
      WY[k] = A[9] - B[9];
      WZ[k] = A[10] - B[10];
    }
    const auto& W = s.walls.list;
    const std::size_t nw = pw.size();
#pragma omp parallel for schedule(static) reduction(max : worst)
    for (std::size_t k = 0; k < nw; ++k) {
      const std::uint32_t a = pw.i[k];
      const Wall& w = W[pw.j[k]];
      const double nx = w.n[0], ny = w.n[1], nz = w.n[2];
      const double d = nx * P.x[a] + ny * P.y[a] + nz * P.z[a] - w.offset;
      const double ra = P.radius[a];
      const double ov = ra - d;
      pw.overlap[k] = ov;
      if (ov <= 0) {
        if (pw.touch[k]) pw.release(k);
        continue;
      }
      pw.touch[k] = 1;
      pw.fn[k] = pw.ftx[k] = pw.fty[k] = pw.ftz[k] = 0;
      pw.mx[k] = pw.my[k] = pw.mz[k] = pw.kn[k] = 0;
      worst = std::max(worst, ov / ra);
      pw.nx[k] = nx; pw.ny[k] = ny; pw.nz[k] = nz;
      pw.reff[k] = ra;
      pw.meff[k] = P.mass[a];
      const double cx = ra * P.wx[a], cy = ra * P.wy[a], cz = ra * P.wz[a];
      pw.vx[k] = P.vx[a] - w.speed * nx - (cy * nz - cz * ny);
      pw.vy[k] = P.vy[a] - w.speed * ny - (cz * nx - cx * nz);
      pw.vz[k] = P.vz[a] - w.speed * nz - (cx * ny - cy * nx);
      pw.wrx[k] = P.wx[a]; pw.wry[k] = P.wy[a]; pw.wrz[k] = P.wz[a];
    }
    worst_overlap = worst;
    pp.list_active();
    pw.list_active();
    s.pp.active = pp.active;
    s.pw.active = pw.active;
  }
  double worst_overlap = 0;

  void forces() {
    geometry();
    for (std::size_t q = 0; q < models.size(); ++q) {
      models[q]->compute(s.pp, history_base[q]);
      models[q]->compute(s.pw, history_base[q]);
    }
    gather();
  }

  void bind_batches() {
    pp.bind(s.pp);
    pw.bind(s.pw);
    for (ContactBatch* b : {&s.pp, &s.pw}) {
      b->dt = s.dt;
      b->n_materials = s.materials.size() ? s.materials.size() : 1;
      b->particles = &s.particles;
    }
    s.pp.wall = false;
    s.pw.wall = true;
  }

  // Per-pair loads packed as one record (force on i, torque on i, torque on j), so the
  // gather's scattered reads of the j side touch one cache line instead of eleven arrays.
  // Records of non-touching pairs are zero (set at the build and when a pair separates),
  // so the gather sums without tests.
  void pack_pair_loads() {
    const Particles& P = s.particles;
    double* out = packed.data();
    const std::uint32_t* act = pp.active.data();
    const std::size_t na = pp.active.size();
#pragma omp parallel for schedule(static)
    for (std::size_t q = 0; q < na; ++q) {
      const std::size_t k = act[q];
      double* o = out + k * kPack;
      const double nx = pp.nx[k], ny = pp.ny[k], nz = pp.nz[k], fn = pp.fn[k];
      const double ftx = pp.ftx[k], fty = pp.fty[k], ftz = pp.ftz[k];
      // n x ft; torque on i: -R_i n x ft + m; on j (force -ft at x_j + R_j n): -R_j n x ft - m
      const double cx = ny * ftz - nz * fty, cy = nz * ftx - nx * ftz, cz = nx * fty - ny * ftx;
      const double ri = P.radius[pp.i[k]], rj = P.radius[pp.j[k]];
      o[0] = fn * nx + ftx; o[1] = fn * ny + fty; o[2] = fn * nz + ftz;
      o[3] = -ri * cx + pp.mx[k]; o[4] = -ri * cy + pp.my[k]; o[5] = -ri * cz + pp.mz[k];
      o[6] = -rj * cx - pp.mx[k]; o[7] = -rj * cy - pp.my[k]; o[8] = -rj * cz - pp.mz[k];
    }
  }

  void gather() {
    pack_pair_loads();
    Particles& P = s.particles;
    const std::size_t n = P.size();
    const double gx = s.gravity[0], gy = s.gravity[1], gz = s.gravity[2];
    const double* L = packed.data();
#pragma omp parallel for schedule(static)
    for (std::size_t a = 0; a < n; ++a) {
      const double m = P.mass[a], ra = P.radius[a];
      double fx = m * gx, fy = m * gy, fz = m * gz, tx = 0, ty = 0, tz = 0;
      for (std::uint32_t k = pp_start[a]; k < pp_start[a + 1]; ++k) {
        const double* o = L + std::size_t(k) * kPack;
        fx += o[0]; fy += o[1]; fz += o[2];
        tx += o[3]; ty += o[4]; tz += o[5];
      }
      for (std::uint32_t q = pj_start[a]; q < pj_start[a + 1]; ++q) {
        const double* o = L + std::size_t(pj_list[q]) * kPack;
        fx -= o[0]; fy -= o[1]; fz -= o[2];
        tx += o[6]; ty += o[7]; tz += o[8];
      }
      for (std::uint32_t k = pw_start[a]; k < pw_start[a + 1]; ++k) {
        if (pw.overlap[k] <= 0) continue;
        const double nx = pw.nx[k], ny = pw.ny[k], nz = pw.nz[k];
        const double ftx = pw.ftx[k], fty = pw.fty[k], ftz = pw.ftz[k];
        fx += pw.fn[k] * nx + ftx; fy += pw.fn[k] * ny + fty; fz += pw.fn[k] * nz + ftz;
        tx += -ra * (ny * ftz - nz * fty) + pw.mx[k];
        ty += -ra * (nz * ftx - nx * ftz) + pw.my[k];
        tz += -ra * (nx * fty - ny * ftx) + pw.mz[k];
      }
      P.fx[a] = fx; P.fy[a] = fy; P.fz[a] = fz;
      P.tx[a] = tx; P.ty[a] = ty; P.tz[a] = tz;
    }
    stats.contacts = pp.active.size();
    // Wall loads: a serial sum in pair order (few thousand contacts; deterministic).
    for (auto& w : s.walls.list) { w.force = {0, 0, 0}; w.contacts = 0; }
    std::size_t wc = 0;
    for (std::size_t k = 0; k < pw.size(); ++k) {
      if (pw.overlap[k] <= 0) continue;
      Wall& w = s.walls.list[pw.j[k]];
      w.force[0] -= pw.fn[k] * pw.nx[k] + pw.ftx[k];
      w.force[1] -= pw.fn[k] * pw.ny[k] + pw.fty[k];
      w.force[2] -= pw.fn[k] * pw.nz[k] + pw.ftz[k];
      ++w.contacts;
      ++wc;
    }
    stats.wall_contacts = wc;
  }

  // ---------------------------------------------------------------- integration
  void half_kick() {
    Particles& P = s.particles;
    const std::size_t n = P.size();
    const double h = 0.5 * s.dt;
#pragma omp parallel for schedule(static)
    for (std::size_t a = 0; a < n; ++a) {
      const double im = h * P.inv_mass[a], ii = h * P.inv_inertia[a];
      P.vx[a] += im * P.fx[a]; P.vy[a] += im * P.fy[a]; P.vz[a] += im * P.fz[a];
      P.wx[a] += ii * P.tx[a]; P.wy[a] += ii * P.ty[a]; P.wz[a] += ii * P.tz[a];
    }
  }

  void drift() {
    Particles& P = s.particles;
    const std::size_t n = P.size();
    const double dt = s.dt;
    double worst = 0;
#pragma omp parallel for schedule(static) reduction(max : worst)
    for (std::size_t a = 0; a < n; ++a) {
      P.x[a] += dt * P.vx[a]; P.y[a] += dt * P.vy[a]; P.z[a] += dt * P.vz[a];
      const double ex = P.x[a] - x0[a], ey = P.y[a] - y0[a], ez = P.z[a] - z0[a];
      worst = std::max(worst, ex * ex + ey * ey + ez * ez);
    }
    max_disp = std::sqrt(worst);
    for (auto& w : s.walls.list) {
      w.offset += dt * w.speed;
      w.displacement_since_build += std::abs(dt * w.speed);
    }
  }

  std::size_t declare_models(std::vector<ContactModel*> m) {
    std::vector<std::string> names;
    history_base.clear();
    for (ContactModel* model : m) {
      history_base.push_back(names.size());
      for (const auto& h : model->history()) names.push_back(h.name);
    }
    // Carry columns over by name (a stage that keeps the same models keeps its springs).
    if (names != history_names) {
      auto remap = [&](ContactStore& st) {
        std::vector<std::vector<double>> cols(names.size(), std::vector<double>(st.size(), 0.0));
        for (std::size_t c = 0; c < names.size(); ++c)
          for (std::size_t o = 0; o < history_names.size(); ++o)
            if (history_names[o] == names[c] && o < st.history.size()) cols[c] = st.history[o];
        st.history.swap(cols);
      };
      remap(pp);
      remap(pw);
    }
    history_names = names;
    history_columns = names.size();
    models = std::move(m);
    return history_columns;
  }
};

DemEngine::DemEngine(SimState& s, EngineOptions opt) : impl_(std::make_unique<Impl>(s, opt)) {
  if (opt.max_overlap_fraction <= 0)
    throw InputError("/dem/max_overlap_fraction: must be > 0");
}
DemEngine::~DemEngine() = default;

void DemEngine::set_contact_models(std::vector<ContactModel*> models) {
  impl_->declare_models(std::move(models));
  impl_->bind_batches();
}
const std::vector<ContactModel*>& DemEngine::contact_models() const { return impl_->models; }

void DemEngine::initial_integrate() {
  impl_->half_kick();
  impl_->drift();
  impl_->s.time += impl_->s.dt;
  ++impl_->s.step;
  ++impl_->s.stage_step;
}

void DemEngine::update_neighbours() {
  Impl& m = *impl_;
  double wall_disp = 0;
  for (const auto& w : m.s.walls.list) wall_disp = std::max(wall_disp, w.displacement_since_build);
  if (m.need_build || m.max_disp + wall_disp > 0.5 * m.opt.skin) {
    m.build();
    m.bind_batches();
  }
}

void DemEngine::compute_forces() {
  Impl& m = *impl_;
  if (m.need_build) { m.build(); m.bind_batches(); }
  m.forces();
}

void DemEngine::final_integrate() { impl_->half_kick(); }

void DemEngine::setup_forces() {
  Impl& m = *impl_;
  // Sort at every stage start, so a resumed run and an uninterrupted one order their
  // particles, pairs and sums alike from here on (bit-identical restarts).
  if (m.opt.sort_every > 0) m.builds_since_sort = m.opt.sort_every;
  m.build();
  m.bind_batches();
  m.s.pp.dt = m.s.pw.dt = 0;  // springs do not advance
  m.forces();
  m.s.pp.dt = m.s.pw.dt = m.s.dt;
}

void DemEngine::step() {
  initial_integrate();
  update_neighbours();
  compute_forces();
  final_integrate();
}

void DemEngine::check_health() const {
  const Impl& m = *impl_;
  const Particles& P = m.s.particles;
  auto where = [&](std::size_t a) {
    std::ostringstream o;
    o << "particle id " << P.id[a] << " at (" << P.x[a] << ", " << P.y[a] << ", " << P.z[a]
      << ") m, step " << m.s.step << ", t = " << m.s.time << " s";
    return o.str();
  };
  // Parallel scans; the lowest offending index is reported, whatever the thread count.
  const std::size_t n = P.size(), none = std::numeric_limits<std::size_t>::max();
  std::size_t bad = none;
#pragma omp parallel for schedule(static) reduction(min : bad)
  for (std::size_t a = 0; a < n; ++a)
    if (!std::isfinite(P.x[a] + P.y[a] + P.z[a] + P.vx[a] + P.vy[a] + P.vz[a] + P.fx[a] +
                       P.fy[a] + P.fz[a] + P.wx[a] + P.wy[a] + P.wz[a]))
      bad = std::min(bad, a);
  if (bad != none)
    throw RunError("numerical blow-up: non-finite state for " + where(bad) +
                   "; the time step is probably above critical");
  // Escape (checked before overlaps: an escaped particle also overlaps its wall hugely).
  const double margin = m.opt.escape_margin > 0 ? m.opt.escape_margin : 4 * m.rmax;
  const auto& W = m.s.walls.list;
  const std::size_t nw = W.size();
  std::size_t out = none;  // particle * nw + wall
#pragma omp parallel for schedule(static) reduction(min : out)
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t k = 0; k < nw; ++k) {
      const auto& w = W[k];
      if (w.n[0] * P.x[a] + w.n[1] * P.y[a] + w.n[2] * P.z[a] - w.offset < -margin)
        out = std::min(out, a * nw + k);
    }
  if (out != none)
    throw RunError("particle left the domain through wall '" + W[out % nw].name + "': " +
                   where(out / nw) + "; the contact stiffness or time step cannot hold it");
  if (m.worst_overlap > m.opt.max_overlap_fraction) {
    // name the worst pair
    double worst = 0; std::size_t who = 0;
    for (std::size_t k = 0; k < m.pp.size(); ++k) {
      const double f = m.pp.overlap[k] / std::min(P.radius[m.pp.i[k]], P.radius[m.pp.j[k]]);
      if (f > worst) { worst = f; who = m.pp.i[k]; }
    }
    for (std::size_t k = 0; k < m.pw.size(); ++k) {
      const double f = m.pw.overlap[k] / P.radius[m.pw.i[k]];
      if (f > worst) { worst = f; who = m.pw.i[k]; }
    }
    std::ostringstream o;
    o << "overlap explosion: overlap " << worst << " x radius (limit "
      << m.opt.max_overlap_fraction << ", /dem/max_overlap_fraction) for " << where(who)
      << "; reduce the time step or the loading rate, or check the stiffness";
    throw RunError(o.str());
  }
}

void DemEngine::force_rebuild() { impl_->need_build = true; }

double DemEngine::kinetic_energy() const {
  const Particles& P = impl_->s.particles;
  double e = 0;
  for (std::size_t a = 0; a < P.size(); ++a)
    e += 0.5 * P.mass[a] * (P.vx[a] * P.vx[a] + P.vy[a] * P.vy[a] + P.vz[a] * P.vz[a]) +
         0.5 * P.inertia[a] * (P.wx[a] * P.wx[a] + P.wy[a] * P.wy[a] + P.wz[a] * P.wz[a]);
  return e;
}

double DemEngine::max_overlap_fraction() const { return impl_->worst_overlap; }
const EngineStats& DemEngine::stats() const { return impl_->stats; }
double DemEngine::skin() const { return impl_->opt.skin; }

json DemEngine::save_history() const {
  const Impl& m = *impl_;
  json out = json::object();
  out["columns"] = m.history_names;
  auto dump = [&](const ContactStore& st) {
    json keys = json::array(), cols = json::array();
    std::vector<std::vector<double>> c(st.history.size());
    for (std::size_t k = 0; k < st.size(); ++k) {
      if (st.overlap[k] <= 0) continue;
      keys.push_back(st.key[k]);
      for (std::size_t q = 0; q < st.history.size(); ++q) c[q].push_back(st.history[q][k]);
    }
    for (auto& v : c) cols.push_back(v);
    return json{{"keys", keys}, {"history", cols}};
  };
  out["pp"] = dump(m.pp);
  out["pw"] = dump(m.pw);
  return out;
}

void DemEngine::load_history(const json& j) {
  Impl& m = *impl_;
  // Build fresh lists, then fill history by key.
  m.build();
  auto fill = [&](ContactStore& st, const json& d) {
    SavedHistory h;
    h.keys = d.at("keys").get<std::vector<std::uint64_t>>();
    for (const auto& c : d.at("history")) h.cols.push_back(c.get<std::vector<double>>());
    std::vector<std::size_t> order(h.keys.size());
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](auto a, auto b) { return h.keys[a] < h.keys[b]; });
    SavedHistory sorted;
    for (auto o : order) sorted.keys.push_back(h.keys[o]);
    sorted.cols.resize(h.cols.size());
    for (std::size_t c = 0; c < h.cols.size(); ++c)
      for (auto o : order) sorted.cols[c].push_back(h.cols[c][o]);
    sorted.restore(st);
  };
  fill(m.pp, j.at("pp"));
  fill(m.pw, j.at("pw"));
  m.bind_batches();
  // Overlaps of the fresh lists: the next rebuild (setup_forces) keeps the history of the
  // pairs that touch, as it does in an uninterrupted run.
  m.geometry();
}

}  // namespace grainlab
