// Neighbour list: linked cells over the particles' bounding box, an optional spatial sort,
// Verlet candidates (a half list by global id, cut-off r_i + r_j + skin), particle-wall
// candidates, and the carry-over of contact history onto the new list.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include <omp.h>

#include "engine_impl.hpp"
#include "grainlab/errors.hpp"

namespace grainlab {

using detail::kNoParticle;

namespace {
// The largest distance of a particle centre from p: how far a rotating plane's turn about p
// is felt (its far parts sweep fastest).
double reach_of(const Particles& P, const std::array<double, 3>& p) {
  double r2 = 0;
  for (std::size_t a = 0; a < P.size(); ++a) {
    const double ex = P.x[a] - p[0], ey = P.y[a] - p[1], ez = P.z[a] - p[2];
    r2 = std::max(r2, ex * ex + ey * ey + ez * ez);
  }
  return std::sqrt(r2);
}
}  // namespace

void DemEngine::Impl::build() {
  // what the builds cost (the stages' rebuild_time, docs/results.md), whichever way out
  struct Clock {
    double& sum;
    double t0 = omp_get_wtime();
    ~Clock() { sum += omp_get_wtime() - t0; }
  } clock{stats.build_seconds};
  drift_now();     // a build lists the particles where this step has them
  drift_bound = -1;  // and its x0 are new (the next kicked pass gives a bound again)
  Particles& P = s.particles;
  const std::size_t n = P.size();
  chunk = chunk_for(n);  // the force pass's chunks for this list (engine_impl.hpp)
  stats.chunk = chunk;
  // The loops over every particle run on the threads' ranges of the force pass
  // (particles_of), so each reads the particles whose lines its core holds (read by one
  // thread, the other half crossed between the cores at every rebuild). Minima and
  // maxima: the same whatever the order.
  rmax = 0; rmin = std::numeric_limits<double>::infinity();
  double lo[3] = {rmin, rmin, rmin}, hi[3] = {-rmin, -rmin, -rmin};
  bool bad_id = false;  // an id outside [0, 2^32) somewhere
#pragma omp parallel
  {
    const auto [a0, a1] = own_particles();
    double r_hi = 0, r_lo = std::numeric_limits<double>::infinity();
    double l[3] = {r_lo, r_lo, r_lo}, h[3] = {-r_lo, -r_lo, -r_lo};
    bool bad = false;
    for (std::size_t a = a0; a < a1; ++a) {
      r_hi = std::max(r_hi, P.radius[a]);
      r_lo = std::min(r_lo, P.radius[a]);
      bad |= P.id[a] < 0 || P.id[a] >= (std::int64_t(1) << 32);
      const double p[3] = {P.x[a], P.y[a], P.z[a]};
      for (int d = 0; d < 3; ++d) { l[d] = std::min(l[d], p[d]); h[d] = std::max(h[d], p[d]); }
    }
#pragma omp critical(grainlab_build_bounds)
    {
      rmax = std::max(rmax, r_hi);
      rmin = std::min(rmin, r_lo);
      for (int d = 0; d < 3; ++d) { lo[d] = std::min(lo[d], l[d]); hi[d] = std::max(hi[d], h[d]); }
      bad_id |= bad;
    }
  }
  if (bad_id)
    for (std::size_t a = 0; a < n; ++a)  // name the first, as a serial check would
      if (P.id[a] < 0 || P.id[a] >= (std::int64_t(1) << 32))
        throw InputError("particle id " + std::to_string(P.id[a]) + " outside [0, 2^32)");
  if (opt.skin <= 0) opt.skin = n ? 0.2 * rmin : 1e-4;  // 0.1 x smallest diameter
  s.skin = opt.skin;

  if (n == 0) {
    pp_cand = {}; pw_cand = {};
    pp.n = pw.n = 0;
    pj_start.assign(1, 0); pj_list.clear(); pj_owner.clear();
    gather_from.clear();
    reach.clear();
    reserve_pair_storage();
    need_build = false;
    return;
  }

  // Linked cells over the particles' bounding box (lo, hi above).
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
#pragma omp parallel
  {
    const auto [a0, a1] = own_particles();
    for (std::size_t a = a0; a < a1; ++a) pc[a] = cell_of(a);
  }

  // Spatial sort: particles in cell order, for cache locality of the pair loops.
  std::vector<std::uint32_t> order;
  const bool sort = opt.sort_every > 0 && !no_sort_once &&
                    (builds_since_sort >= opt.sort_every || stats.rebuilds == 0);
  no_sort_once = false;
  if (sort) {
    order.resize(n);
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

  // The particles' centres and radii in cell order, a column each: the three cells of a
  // neighbour row (x - 1, x, x + 1) are one contiguous run of clist, so a particle's
  // search reads nine runs instead of 27 scattered cells (cell_search.hpp). (Borrowing
  // the force pass's xr for them instead cost 2 % on two threads: written here by one
  // thread, its lines then had to move to the thread that packs them.)
  cell_cols.resize(4 * n);
  double* cols = cell_cols.data();
  const detail::CellColumns cc{cols, cols + n, cols + 2 * n, cols + 3 * n, clist.data()};
#pragma omp parallel
  {  // in cell order, which after a sort is the particles' (their ranges)
    const auto [q0, q1] = own_particles();
    for (std::size_t q = q0; q < q1; ++q) {
      const std::uint32_t a = clist[q];
      cols[q] = P.x[a]; cols[n + q] = P.y[a]; cols[2 * n + q] = P.z[a]; cols[3 * n + q] = P.radius[a];
    }
  }
  // the highest particle index in each cell: a run whose cells hold none above a is skipped
  // (after a spatial sort, the runs below and behind a's cell)
  cell_top.assign(ncell, 0);
  for (long c = 0; c < ncell; ++c)
    if (cstart[c + 1] > cstart[c]) cell_top[c] = clist[cstart[c + 1] - 1];  // ascending in a cell
  const double skin = opt.skin;
  // Partners b > a of particle a within r_a + r_b + skin, written from out[w] on (room
  // for every particle of the runs is made first); returns the new w.
  const long nx = dims[0], ny = dims[1], nz = dims[2];
  auto search = [&](std::size_t a, std::vector<std::uint32_t>& out, std::size_t w) {
    const long c = pc[a];
    const long cx = c % nx, cy = (c / nx) % ny, cz = c / (nx * ny);
    const long x_lo = std::max(cx - 1, 0L), x_hi = std::min(cx + 1, nx - 1);
    const std::uint32_t self = static_cast<std::uint32_t>(a);
    for (long z = std::max(cz - 1, 0L); z <= std::min(cz + 1, nz - 1); ++z)
      for (long y = std::max(cy - 1, 0L); y <= std::min(cy + 1, ny - 1); ++y) {
        const long row = (z * ny + y) * nx;
        std::uint32_t top = 0;
        for (long x = x_lo; x <= x_hi; ++x) top = std::max(top, cell_top[row + x]);
        if (top <= self) continue;  // no partner above a here
        const std::uint32_t q0 = cstart[row + x_lo], q1 = cstart[row + x_hi + 1];
        if (w + (q1 - q0) > out.size()) out.resize(2 * (w + (q1 - q0)));
        w = run_search(cc, q0, q1, P.x[a], P.y[a], P.z[a], P.radius[a], skin, self, out.data(), w);
      }
    return w;
  };
  // One search pass: each thread appends the partners of its contiguous block of
  // particles to its own buffer; then the rows are placed in particle order. Rows are
  // sorted, so the list does not depend on the thread count. The blocks hold equal
  // numbers of the last list's candidates (equal blocks of particles left the second
  // thread waiting: the lower part of a settled packing is denser).
  auto& C = pp_cand;
  const std::size_t nt = std::size_t(omp_get_max_threads());
  std::vector<std::size_t> block(nt + 1, n);
  block[0] = 0;
  for (std::size_t t = 1; t < nt; ++t) {
    const bool old = C.start.size() == n + 1 && C.start[n] > 0;
    block[t] = old ? std::size_t(std::lower_bound(C.start.begin(), C.start.end(),
                                                  std::uint32_t(C.start[n] * t / nt)) - C.start.begin())
                   : n * t / nt;
    block[t] = std::clamp(block[t], block[t - 1], n);
  }
  C.start.assign(n + 1, 0);
  const std::size_t nmat = s.materials.size() ? s.materials.size() : 1;
  found.resize(nt);  // kept between builds: no page faults for fresh buffers
  std::vector<std::size_t> found_count(nt, 0);  // how many partners each thread found
  pj_count.resize(nt);
  wall_found.resize(nt);
  std::size_t npairs = 0;
  // A pair whose partner (the particle that is not the row's) lies in another chunk than
  // the row goes into a CSR by partner, pair indices ascending (a fixed gather order); a
  // pair within one chunk hands its partner the load in the chunk's own loop
  // (force_pass.cpp). Each thread counts its rows' such pairs by partner; a partner's
  // entries then take thread 0's pairs first, and so on: ascending, whatever the team.
  auto crosses = [&](std::size_t k) { return chunk_of(C.row(k)) != chunk_of(C.partner(k)); };
  const auto& W = s.walls.list;  // particle-wall candidates: by particle, walls ascending
  auto& D = pw_cand;
  D.start.assign(n + 1, 0);
#pragma omp parallel num_threads(nt)
  {
    const std::size_t tid = std::size_t(omp_get_thread_num()), team = std::size_t(omp_get_num_threads());
    auto& buf = found[tid];  // storage only: its first w entries are this build's
    std::size_t w = 0;
    // a smaller team than asked (never seen): its last thread takes the rest
    const std::size_t first = block[tid], last = tid + 1 == team ? n : block[tid + 1];
    for (std::size_t a = first; a < last; ++a) {
      const std::size_t before = w;
      w = search(a, buf, w);
      C.start[a + 1] = static_cast<std::uint32_t>(w - before);
    }
    found_count[tid] = w;
#pragma omp barrier
    {  // this thread's rows start after the earlier threads' pairs (the serial running
       // sum over every row took 90 us of a 2.1 ms two-thread rebuild, far state)
      std::uint32_t at = 0;
      for (std::size_t t = 0; t < tid; ++t) at += static_cast<std::uint32_t>(found_count[t]);
      for (std::size_t a = first; a < last; ++a) C.start[a + 1] = at += C.start[a + 1];
    }
#pragma omp single
    {
      npairs = 0;
      for (std::size_t t = 0; t < team; ++t) npairs += found_count[t];
      C.i.resize(npairs);
      C.j.resize(npairs);
      C.pair_type.resize(npairs);
      C.slot.resize(npairs);
    }
    auto& count = pj_count[tid];
    count.assign(n, 0);
    auto& walls = wall_found[tid];
    walls.clear();
    if (first < last) {
      std::copy(buf.begin(), buf.begin() + std::ptrdiff_t(w), C.j.begin() + C.start[first]);
      std::fill(C.slot.begin() + C.start[first], C.slot.begin() + C.start[last], 0u);
      for (std::size_t a = first; a < last; ++a) {
        // within one particle, partners by index: locality and a fixed order; the roles
        // i and j by global id, so a re-sort never swaps them (history keeps its sign)
        std::sort(C.j.begin() + C.start[a], C.j.begin() + C.start[a + 1]);
        for (std::size_t q = C.start[a]; q < C.start[a + 1]; ++q) {
          const std::uint32_t b = C.j[q];
          const bool a_first = P.id[a] < P.id[b];
          C.i[q] = a_first ? static_cast<std::uint32_t>(a) : b;
          C.j[q] = a_first ? b : static_cast<std::uint32_t>(a);
          C.pair_type[q] = static_cast<std::uint16_t>(P.material[C.i[q]] * nmat + P.material[C.j[q]]);
          count[C.partner(q)] += crosses(q);
        }
        for (std::size_t wi = 0; wi < W.size(); ++wi) {
          const auto& wl = W[wi];
          const double d = wl.n[0] * P.x[a] + wl.n[1] * P.y[a] + wl.n[2] * P.z[a] - wl.offset;
          if (d < P.radius[a] + skin) walls.push_back(static_cast<std::uint32_t>(wi));
        }
        D.start[a + 1] = static_cast<std::uint32_t>(walls.size());  // this thread's, so far
      }
    }
#pragma omp barrier
#pragma omp single
    {
      pj_start.assign(n + 1, 0);
      for (std::size_t b = 0; b < n; ++b) {
        std::uint32_t at = pj_start[b];
        for (std::size_t t = 0; t < team; ++t) {
          const std::uint32_t c = pj_count[t][b];
          pj_count[t][b] = at;  // where thread t's pairs with partner b go
          at += c;
        }
        pj_start[b + 1] = at;
      }
      pj_list.resize(pj_start[n]);
      pj_owner.resize(pj_start[n]);
      std::uint32_t before = 0;  // the earlier threads' wall candidates
      for (std::size_t t = 0; t < team; ++t) {
        const std::size_t b0 = block[t], b1 = t + 1 == team ? n : block[t + 1];
        for (std::size_t a = b0; a < b1; ++a) D.start[a + 1] += before;
        before += static_cast<std::uint32_t>(wall_found[t].size());
      }
      D.i.resize(before);
      D.j.resize(before);
      D.pair_type.resize(before);
      D.slot.assign(before, 0);
    }
    if (first < last) {
      for (std::uint32_t k = C.start[first]; k < C.start[last]; ++k)
        if (crosses(k)) pj_list[count[C.partner(k)]++] = k;
      for (std::size_t b = first; b < last; ++b)
        std::fill(pj_owner.begin() + pj_start[b], pj_owner.begin() + pj_start[b + 1], std::uint32_t(b));
      for (std::size_t a = first, e = D.start[first]; a < last; ++a)
        for (; e < D.start[a + 1]; ++e) {
          const std::uint32_t wi = walls[e - D.start[first]];
          D.i[e] = static_cast<std::uint32_t>(a);
          D.j[e] = wi;
          D.pair_type[e] = static_cast<std::uint16_t>(P.material[a] * nmat + W[wi].material);
        }
    }
  }
  index_gather_sources();

  carry_history(order.empty() ? nullptr : &order);
  reserve_pair_storage();
  x0.resize(n); y0.resize(n); z0.resize(n);
#pragma omp parallel
  {
    const auto [a0, a1] = own_particles();
    std::copy(P.x.begin() + std::ptrdiff_t(a0), P.x.begin() + std::ptrdiff_t(a1), x0.begin() + std::ptrdiff_t(a0));
    std::copy(P.y.begin() + std::ptrdiff_t(a0), P.y.begin() + std::ptrdiff_t(a1), y0.begin() + std::ptrdiff_t(a0));
    std::copy(P.z.begin() + std::ptrdiff_t(a0), P.z.begin() + std::ptrdiff_t(a1), z0.begin() + std::ptrdiff_t(a0));
  }
  wall_offset0.clear();
  wall_n0.clear();
  wall_point0.clear();
  for (auto& w : s.walls.list) {
    w.displacement_since_build = 0;
    wall_offset0.push_back(w.offset);
    wall_n0.push_back(w.n);
    wall_point0.push_back(w.point);
    w.reach = w.rotates() ? reach_of(P, w.point) : 0.0;
  }
  max_disp = 0;
  need_build = false;
  ++stats.rebuilds;
  stats.pairs = npairs;
}

// The last force pass's contacts (with the particle indices before this build's sort)
// find their candidates in the new list: slot[k] points at their history, and their
// indices are rewritten to the new order (so a second build before the next force pass
// carries them again). A contact without a candidate (impossible while the rebuild
// criterion holds) loses its history.
void DemEngine::Impl::carry_history(const std::vector<std::uint32_t>* order) {
  std::vector<std::uint32_t> inv;
  if (order) {
    inv.resize(order->size());
    for (std::size_t k = 0; k < order->size(); ++k) inv[(*order)[k]] = static_cast<std::uint32_t>(k);
  }
  const std::size_t n = s.particles.size();
  auto renumber = [&](std::uint32_t a) { return a < inv.size() ? inv[a] : a; };
  auto carry = [&](detail::ContactSet& set, detail::Candidates& cand, bool wall) {
    const long m = static_cast<long>(set.n);
#pragma omp parallel for schedule(static)
    for (long q = 0; q < m; ++q) {
      if (set.i[q] == kNoParticle || set.i[q] >= n) { set.i[q] = kNoParticle; continue; }
      const std::uint32_t a = renumber(set.i[q]);
      const std::uint32_t b = wall ? set.j[q] : renumber(set.j[q]);
      const long k = wall ? cand.find_wall(a, b) : cand.find(a, b);
      if (k < 0) { set.i[q] = kNoParticle; continue; }
      cand.slot[k] = static_cast<std::uint32_t>(q + 1);
      set.i[q] = a;
      set.j[q] = b;
    }
  };
  carry(pp, pp_cand, false);
  carry(pw, pw_cand, true);
}

void DemEngine::Impl::index_gather_sources() {
  const std::size_t n = s.particles.size();
  const std::size_t chunks = (n + chunk - 1) / chunk;
  gather_from.resize(chunks);
  reach.resize(chunks);
#pragma omp parallel for schedule(static)
  for (std::size_t c = 0; c < chunks; ++c) {
    std::uint32_t lowest = static_cast<std::uint32_t>(c);  // its own rows
    const std::size_t a0 = c * chunk, a1 = std::min(n, a0 + chunk);
    for (std::uint32_t e = pj_start[a0]; e < pj_start[a1]; ++e)
      lowest = std::min(lowest, static_cast<std::uint32_t>(chunk_of(pp_cand.row(pj_list[e]))));
    gather_from[c] = lowest;
    std::uint32_t highest = static_cast<std::uint32_t>(c);
    for (std::uint32_t k = pp_cand.start[a0]; k < pp_cand.start[a1]; ++k)
      highest = std::max(highest, static_cast<std::uint32_t>(chunk_of(pp_cand.partner(k))));
    reach[c] = highest;
  }
}

void DemEngine::Impl::reserve_pair_storage() {
  const std::size_t n = s.particles.size();
  pp.reserve(pp_cand.size(), history_columns);
  pw.reserve(pw_cand.size(), history_columns);
  touch_pp.resize(pp_cand.size());
  touch_pw.resize(pw_cand.size());
  src_pp.resize(pp.capacity());
  src_pw.resize(pw.capacity());
  loads.resize((pp.capacity() + 1) * kLoad);
  std::fill_n(loads.begin(), kLoad, 0.0);  // record 0: "no contact", what the gather reads then
  const std::size_t chunks = (n + chunk - 1) / chunk;
  count_pp.resize(chunks + 1);
  count_pw.resize(chunks + 1);
  chunk_worst.resize(chunks);
  xr.resize(4 * n);
  pk.resize(kPart * n);
}

}  // namespace grainlab
