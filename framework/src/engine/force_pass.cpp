// The force pass of one step, in fixed chunks of particles (see engine_impl.hpp):
//   pack     each thread writes its particles' records (what the pair loops read)
//   detect   every Verlet candidate is tested (squared distance against (r_i + r_j)^2,
//            pair_detect.hpp); the touching ones are listed, per chunk; sums over the
//            threads' ranges, in thread order, give each chunk its first place in the
//            step's compact contact set
//   contact  per chunk: the touching pairs' geometry and carried history are written into
//            the contact set, the contact models run on the chunk's slice (one call per
//            model per chunk), and each pair's load on its row's particle (the lower
//            index, which the chunk owns) is added; the load on its partner is summed in
//            the chunk when the partner is one of its particles, else packed into a record
//   gather   per chunk: its particles add the records of the pairs they are partner in
//            whose row is in an earlier chunk, then their wall contacts (and, in
//            compute_forces_and_kick, the final half kick and the health tests). A
//            pair's row is never after its partner's, so a thread gathers a chunk right
//            after its contact work once the rows it needs are done, and the rest once
//            the previous thread has handed its tail over.
// No barrier inside the pass: threads wait only for their neighbours (detail::HandOver),
// on ranges sized to equal busy times (work_split.hpp).
// Loops run flat over pairs (no short per-particle loops: their exits mispredict). Each
// particle's force is summed in the same order whatever the thread count (the chunks
// follow the particle count alone): gravity, external loads (particle fields), pairs in
// its row, the sum of the pairs it is partner in within its chunk, those it is partner in
// from earlier chunks, walls.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <numeric>
#include <thread>

#include <omp.h>

#include "engine_impl.hpp"
#include "grainlab/errors.hpp"

namespace grainlab {

namespace {

std::uint32_t detect_walls(std::uint32_t k0, std::uint32_t k1, const double* __restrict X,
                           const std::uint32_t* __restrict CI, const std::uint32_t* __restrict CJ,
                           const std::vector<Wall>& W, std::uint32_t* __restrict slot,
                           std::uint32_t* __restrict T) {
  std::uint32_t w = k0;
  for (std::uint32_t k = k0; k < k1; ++k) {
    const double* A = X + 4 * std::size_t(CI[k]);
    const Wall& wl = W[CJ[k]];
    const double d = wl.n[0] * A[0] + wl.n[1] * A[1] + wl.n[2] * A[2] - wl.offset;
    const bool t = A[3] - d > 0;
    T[w] = k;
    w += t;
    slot[k] &= 0u - std::uint32_t(t);
  }
  return w - k0;
}

// History of contacts [q0, q1) from their places in the last step (src: 1 + place, 0 for a
// new contact, whose index -1 reads the zero ahead of each column). Three columns at a
// time, so each contact's source index is read once per three.
void carry(detail::ContactSet& set, const std::uint32_t* __restrict src, std::uint32_t q0,
           std::uint32_t q1) {
  const std::size_t ncol = set.columns();
  std::size_t h = 0;
  for (; h + 3 <= ncol; h += 3) {
    double *__restrict t0 = set.hist[h], *__restrict t1 = set.hist[h + 1],
           *__restrict t2 = set.hist[h + 2];
    const double *__restrict f0 = set.hist_prev[h] - 1, *__restrict f1 = set.hist_prev[h + 1] - 1,
                 *__restrict f2 = set.hist_prev[h + 2] - 1;
    for (std::uint32_t q = q0; q < q1; ++q) {
      const std::uint32_t s = src[q];
      t0[q] = f0[s]; t1[q] = f1[s]; t2[q] = f2[s];
    }
  }
  for (; h < ncol; ++h) {
    double* __restrict t = set.hist[h];
    const double* __restrict f = set.hist_prev[h] - 1;
    for (std::uint32_t q = q0; q < q1; ++q) t[q] = f[src[q]];
  }
}

// Spins, then yields: the producer is a thread of the same team, normally microseconds
// away, but on a busy machine it may have lost its core.
void wait_for(const std::atomic<std::uint64_t>& flag, std::uint64_t pass) {
  for (int spin = 0; flag.load(std::memory_order_acquire) != pass; ++spin)
    if (spin > 2000) std::this_thread::yield();
}

}  // namespace

std::pair<std::size_t, std::size_t> DemEngine::Impl::particles_of(std::size_t t, std::size_t nt) const {
  const std::size_t n = s.particles.size(), chunks = (n + chunk - 1) / chunk;
  std::size_t c0, c1;
  if (split.threads() == nt && split.chunks() == chunks) {
    c0 = split.start(t);
    c1 = split.start(t + 1);
  } else {  // before the first pass, or a new team or particle count: equal ranges
    const std::size_t share = chunks / nt, extra = chunks % nt;
    c0 = t * share + std::min(t, extra);
    c1 = c0 + share + (t < extra ? 1 : 0);
  }
  return {std::min(n, c0 * chunk), std::min(n, c1 * chunk)};
}

std::pair<std::size_t, std::size_t> DemEngine::Impl::own_particles() const {
  return particles_of(std::size_t(omp_get_thread_num()), std::size_t(omp_get_num_threads()));
}

// need[t]: the lowest chunk whose rows thread t's chunks read; tail_from[t]: where the
// part of thread t's range that thread t + 1 needs begins. The hand-over works while every
// thread needs rows of the previous thread at most.
void DemEngine::Impl::plan_hand_over(std::size_t chunks, std::size_t nt) {
  split.prepare(chunks, nt);
  need.assign(nt, 0);
  tail_from.assign(nt, 0);
  handed_over = true;
  for (std::size_t t = 0; t < nt; ++t) {
    const std::size_t lo = split.start(t), hi = split.start(t + 1);
    std::size_t low = lo;
    for (std::size_t c = lo; c < hi; ++c) low = std::min<std::size_t>(low, gather_from[c]);
    need[t] = low;
    tail_from[t] = hi;
    if (t > 0) {
      if (low < split.start(t - 1)) handed_over = false;
      tail_from[t - 1] = std::max(low, split.start(t - 1));
    }
  }
}

// The views and mailboxes of this pass (thread_views.hpp): possible where every thread has
// chunks and its rows reach no further than the next thread's range, with the hand-over,
// and used when boundary_way says so; else the threads share xr and pk as one thread does.
void DemEngine::Impl::plan_views(std::size_t chunks, std::size_t nt) {
  views_possible = views_on = false;
  const std::size_t n = s.particles.size();
  if (nt < 2 || !handed_over || chunks < nt) return;
  view_top.resize(nt);
  for (std::size_t t = 0; t < nt; ++t) {
    const std::size_t c_lo = split.start(t), c_hi = split.start(t + 1);
    if (c_lo == c_hi) return;
    std::size_t top = c_hi;  // the chunks [c_lo, top) hold what its rows read
    for (std::size_t c = c_lo; c < c_hi; ++c) top = std::max<std::size_t>(top, reach[c] + 1);
    if (top > (t + 1 < nt ? split.start(t + 2) : chunks)) return;
    view_top[t] = top;
  }
  views_possible = true;
  if (boundary_way.way() != detail::BoundaryChoice::Way::streamed) return;
  views.resize(nt);
  mailbox.resize(nt);
  mail_start.resize(chunks);
  for (std::size_t t = 0; t < nt; ++t) {
    const std::size_t c_lo = split.start(t), c_hi = split.start(t + 1);
    views[t].place(c_lo * chunk, std::min(n, view_top[t] * chunk));
    std::size_t entries = 0;  // at most: every entry of the chunks that gather late
    for (std::size_t c = c_lo; c < c_hi; ++c)
      if (gather_from[c] < c_lo)
        entries += pj_start[std::min(n, (c + 1) * chunk)] - pj_start[c * chunk];
    mailbox[t].fit(kLoad * entries + 2);
  }
  views_on = true;
  ++stats.boundary_views;
}

void DemEngine::Impl::bind_batches() {
  pp.view(s.pp, 0, pp.n);
  pw.view(s.pw, 0, pw.n);
  for (ContactBatch* b : {&s.pp, &s.pw}) {
    b->dt = s.dt;
    b->n_materials = s.materials.size() ? s.materials.size() : 1;
    b->particles = &s.particles;
  }
  s.pp.wall = false;
  s.pw.wall = true;
}

void DemEngine::Impl::forces(bool kick, bool scan) {
  Particles& P = s.particles;
  const std::size_t n = P.size();
  const std::size_t chunks = (n + chunk - 1) / chunk;
  reserve_pair_storage();  // no-op unless particles or models changed since the build
  const auto& W = s.walls.list;
  const double gx = s.gravity[0], gy = s.gravity[1], gz = s.gravity[2];
  const double h = 0.5 * s.dt;
  // External loads a component set (a fluid's drag at its coupling step): added in every
  // pass, so they act on every step until the component sets them again.
  auto column = [&](const char* name, int k) -> const double* {
    const ParticleField* f = P.find_field(name);
    return f ? f->columns.at(k).data() : nullptr;
  };
  const double *EX = column(kExternalForce, 0), *EY = column(kExternalForce, 1),
               *EZ = column(kExternalForce, 2);
  const double *MX = column(kExternalTorque, 0), *MY = column(kExternalTorque, 1),
               *MZ = column(kExternalTorque, 2);
  const std::uint32_t* pst = pp_cand.start.data();
  const std::uint32_t* wst = pw_cand.start.data();

  std::exception_ptr error;
  std::size_t error_chunk = chunks;

  // pairs a particle is partner in from earlier chunks (their records, in candidate
  // order; record 0 for those not touching), then walls: the rest of chunk c's loads
  // kcut: with views, for a chunk gathered after the previous thread's hand-over, the first
  // candidate of this thread's rows (those before are in the mailbox), else 0
  auto gather = [&](std::size_t c, int& trouble, std::size_t tid, std::uint32_t kcut) {
    const double* __restrict L = loads.data();
    const std::uint32_t* __restrict slot = pp_cand.slot.data();
    const std::uint32_t* __restrict PJ = pj_list.data();
    const std::uint32_t* __restrict PO = pj_owner.data();
    double *__restrict FX = P.fx.data(), *__restrict FY = P.fy.data(),
           *__restrict FZ = P.fz.data(), *__restrict TX = P.tx.data(),
           *__restrict TY = P.ty.data(), *__restrict TZ = P.tz.data();
    const std::size_t a0 = c * chunk, a1 = std::min(n, a0 + chunk);
    if (kcut) {  // pairs whose row is the previous thread's: their loads from the mailbox
      const double* __restrict M = mailbox[tid].data() + kLoad * std::size_t(mail_start[c]);
      for (std::uint32_t e = pj_start[a0]; e < pj_start[a1]; ++e) {
        const std::uint32_t a = PO[e], k = PJ[e];
        const double* o;
        if (k < kcut) {  // a branch: the slot of such a pair is not to be read
          o = M;
          M += kLoad;
        } else {
          o = L + std::size_t(slot[k]) * kLoad;
        }
        FX[a] += o[0]; FY[a] += o[1]; FZ[a] += o[2];
        TX[a] += o[3]; TY[a] += o[4]; TZ[a] += o[5];
      }
    } else {  // every other chunk: no mailbox, and the loop stays free of the branch
      for (std::uint32_t e = pj_start[a0]; e < pj_start[a1]; ++e) {
        const std::uint32_t a = PO[e];
        const double* o = L + std::size_t(slot[PJ[e]]) * kLoad;  // 0: zero record
        FX[a] += o[0]; FY[a] += o[1]; FZ[a] += o[2];
        TX[a] += o[3]; TY[a] += o[4]; TZ[a] += o[5];
      }
    }
    for (std::uint32_t q = count_pw[c]; q < count_pw[c + 1]; ++q) {
      const std::uint32_t a = pw.i[q];
      const double ra = P.radius[a];
      const double nx = pw.nx[q], ny = pw.ny[q], nz = pw.nz[q];
      const double ftx = pw.ftx[q], fty = pw.fty[q], ftz = pw.ftz[q];
      FX[a] += pw.fn[q] * nx + ftx; FY[a] += pw.fn[q] * ny + fty; FZ[a] += pw.fn[q] * nz + ftz;
      TX[a] += -ra * (ny * ftz - nz * fty) + pw.mx[q];
      TY[a] += -ra * (nz * ftx - nx * ftz) + pw.my[q];
      TZ[a] += -ra * (nx * fty - ny * ftx) + pw.mz[q];
    }
    if (kick) {  // the chunk's loads are complete: the final half kick, as half_kick() does it
      // (and the speed the next step's first half kick will give, for the drift's bound)
      chunk_speed[c] = steps.half_kick_next_speed(P, a0, a1, h);
      // and its kinetic energy while its velocities are in cache (a pass of its own over
      // the particles was 2-3 % of a bench step)
      chunk_energy[c] = detail::kinetic_energy_of(P, a0, a1);
    }
    if (kick && scan) trouble |= unhealthy(a0, a1);  // the chunk's state for this step is final
  };

  // Thread u - 1, its tail done: the loads on thread u's particles of the pairs in its rows,
  // streamed into u's mailbox in the order u's gather adds them (chunk by chunk, then
  // pair order), with each chunk's first entry.
  auto post_loads = [&](std::size_t u) {
    const double* __restrict L = loads.data();
    const std::uint32_t* __restrict slot = pp_cand.slot.data();
    const std::uint32_t* __restrict PJ = pj_list.data();
    const std::size_t c_lo = split.start(u), c_hi = split.start(u + 1);
    const std::uint32_t kcut = pst[c_lo * chunk];
    double* __restrict M = mailbox[u].data();
    std::uint32_t m = 0;
    for (std::size_t c = c_lo; c < c_hi; ++c) {
      mail_start[c] = m;
      if (gather_from[c] >= c_lo) continue;  // no pair of u's there
      const std::size_t a0 = c * chunk, a1 = std::min(n, a0 + chunk);
      for (std::uint32_t e = pj_start[a0]; e < pj_start[a1]; ++e) {
        const std::uint32_t k = PJ[e];
        if (k >= kcut) continue;
        detail::stream_copy(M + kLoad * std::size_t(m), L + std::size_t(slot[k]) * kLoad, kLoad);
        ++m;
      }
    }
    detail::stream_fence();
  };

  // The plan of this pass: the threads' ranges and what each needs of the others.
  const std::size_t nt = std::size_t(omp_get_max_threads());
  const double pass_start = omp_get_wtime();
  plan_hand_over(chunks, nt);
  plan_views(chunks, nt);
  pp.swap_history();  // last step's springs, by last step's order
  pw.swap_history();
  bind_batches();  // the batches' fixed fields; the spans over [0, n) after the pass
  const std::uint64_t pass = ++passes;
  if (hand_over_slots < nt) {
    hand_over_slots = nt;
    hand_over = std::make_unique<detail::HandOver[]>(hand_over_slots);
  }
  count_pp[0] = count_pw[0] = 0;
  scanned_trouble = 0;
  kicked_energy_step = -1;
  chunk_energy.resize(chunks);
  chunk_speed.resize(chunks);
  // this step's first half kick and drift, if deferred to here (engine_impl.hpp)
  const bool drift = drift_deferred;
  drift_deferred = false;
  thread_disp.assign(nt, 0.0);
  bool wrong_team = false;

  // No barrier inside the pass where a thread waits only for its neighbours: packed (its
  // particles' records are written: the previous thread's pairs read them), counted (its
  // contacts are counted, so the next thread knows where its own start) and done (its
  // tail's loads are in: the next thread's gather reads them).
#pragma omp parallel num_threads(nt)
  if (std::size_t(omp_get_num_threads()) != nt) {
#pragma omp atomic write
    wrong_team = true;
  } else {
    const std::size_t tid = std::size_t(omp_get_thread_num());
    const std::size_t c_lo = split.start(tid), c_hi = split.start(tid + 1);
    const double t_start = omp_get_wtime();
    double waited = 0;
    auto wait = [&](const std::atomic<std::uint64_t>& flag) {
      if (flag.load(std::memory_order_acquire) == pass) return;
      const double t0 = omp_get_wtime();
      wait_for(flag, pass);
      waited += omp_get_wtime() - t0;
    };
    // the records this thread's pairs read: its view, or the shared arrays
    double* const XR = views_on ? views[tid].xr() : xr.data();
    double* const PK = views_on ? views[tid].pk() : pk.data();
    {
      const auto [a0, a1] = particles_of(tid, nt);
      static_assert(kPart == 8, "particle_records.hpp packs 8 doubles a particle");
      if (drift)  // the step's deferred kick and drift, of the particles this thread packs
        thread_disp[tid] = steps.kick_drift(P, x0.data(), y0.data(), z0.data(), a0, a1, s.dt, h);
      pack_particles(P, XR, PK, a0, a1);
      if (views_on && tid > 0) {  // the head the previous thread's rows reach, into its view
        auto& U = views[tid - 1];
        const std::size_t h1 = std::min(a1, U.v1);
        if (h1 > a0) {
          detail::stream_copy(U.xr() + 4 * a0, XR + 4 * a0, 4 * (h1 - a0));
          detail::stream_copy(U.pk() + kPart * a0, PK + kPart * a0, kPart * (h1 - a0));
        }
        detail::stream_fence();
      }
    }
    hand_over[tid].packed.store(pass, std::memory_order_release);

    // ---- detect: chunk c's touching pairs, counted in count[c + 1] ------------------
    std::size_t packed_below = c_hi, next = tid + 1;  // chunks known packed; whom to ask next
    for (std::size_t c = c_lo; c < c_hi; ++c) {
      for (; next < nt && reach[c] >= packed_below; ++next) {  // partners in later threads' chunks
        wait(hand_over[next].packed);
        if (views_on && next == tid + 1) {  // the head the next thread streamed in: read in order
          const std::size_t h0 = split.start(next) * chunk, h1 = views[tid].v1;
          detail::warm_lines(XR + 4 * h0, 4 * (h1 - h0));
          detail::warm_lines(PK + kPart * h0, kPart * (h1 - h0));
        }
        packed_below = split.start(next + 1);
      }
      const std::size_t a0 = c * chunk, a1 = std::min(n, a0 + chunk);
      count_pp[c + 1] = detect_pairs(pst[a0], pst[a1], XR, pp_cand.i.data(),
                                     pp_cand.j.data(), pp_cand.slot.data(), touch_pp.data());
      count_pw[c + 1] = detect_walls(wst[a0], wst[a1], XR, pw_cand.i.data(),
                                     pw_cand.j.data(), W, pw_cand.slot.data(), touch_pw.data());
    }
    // chunk c's contacts start at count[c] in the compact set: this thread's sums, after
    // the previous thread's last (count[c_lo], final once it says counted)
    for (std::size_t c = c_lo + 1; c < c_hi; ++c) {
      count_pp[c + 1] += count_pp[c];
      count_pw[c + 1] += count_pw[c];
    }
    if (tid > 0) wait(hand_over[tid - 1].counted);
    if (c_hi > c_lo) {
      const std::uint32_t before_pp = count_pp[c_lo], before_pw = count_pw[c_lo];
      for (std::size_t c = c_lo; c < c_hi; ++c) {
        count_pp[c + 1] += before_pp;
        count_pw[c + 1] += before_pw;
      }
    }
    hand_over[tid].counted.store(pass, std::memory_order_release);

    // ---- contact: geometry, history, models, loads; and gather where it can ---------
    // Each thread takes one contiguous range of chunks [c_lo, c_hi). Chunk c can be
    // gathered once the rows of chunks [gather_from[c], c] are done; the rows a thread
    // needs from before c_lo are the tail of the previous thread's range. So a thread
    // whose tail the next one needs does that tail first and says so (hand_over), then
    // the rest of its range in order; each chunk is gathered right after its contact work
    // when its rows are done by then (the records still in cache), else at the end, after
    // the previous thread's hand-over. Where the rows reach back further than one thread
    // (a few chunks per thread), a barrier stands in. Whichever thread does it, a
    // particle's load is summed in the same order.
    ContactBatch slice_pp = s.pp, slice_pw = s.pw;  // per-thread views, reused
    const std::size_t tail = handed_over ? tail_from[tid] : c_hi;
    int trouble = 0;  // the health scan's verdict on this thread's particles
    auto contact_work = [&](std::size_t c) {
      const std::size_t a0 = c * chunk, a1 = std::min(n, a0 + chunk);
      const std::uint32_t q0 = count_pp[c], q1 = count_pp[c + 1];
      const std::uint32_t w0 = count_pw[c], w1 = count_pw[c + 1];
      double worst = 0;
      {  // particle pairs (pair_geometry.hpp)
        static_assert(kPart == 8, "pair_geometry reads 8 doubles a particle");
        const detail::PairSources in{XR,                PK,
                                     pp_cand.i.data(),  pp_cand.j.data(),
                                     pp_cand.pair_type.data(), pp_cand.slot.data(),
                                     touch_pp.data() + pst[a0] - q0,  // by q
                                     src_pp.data()};
        worst = pair_geometry(in, pp, q0, q1);
      }
      {  // particle-wall pairs
        const std::uint32_t* __restrict CI = pw_cand.i.data();
        const std::uint32_t* __restrict CJ = pw_cand.j.data();
        const std::uint16_t* __restrict PT = pw_cand.pair_type.data();
        std::uint32_t* __restrict slot = pw_cand.slot.data();
        const std::uint32_t* __restrict T = touch_pw.data() + wst[a0] - w0;
        std::uint32_t* __restrict SRC = src_pw.data();
        for (std::uint32_t q = w0; q < w1; ++q) {
          const std::uint32_t k = T[q], a = CI[k];
          const Wall& w = W[CJ[k]];
          const double nx = w.n[0], ny = w.n[1], nz = w.n[2];
          const double ra = P.radius[a];
          const double d = nx * P.x[a] + ny * P.y[a] + nz * P.z[a] - w.offset;
          const double ov = ra - d;
          worst = std::max(worst, ov / ra);
          pw.i[q] = a; pw.j[q] = CJ[k]; pw.pair_type[q] = PT[k];
          pw.overlap[q] = ov;
          pw.nx[q] = nx; pw.ny[q] = ny; pw.nz[q] = nz;
          pw.reff[q] = ra;
          pw.meff[q] = P.mass[a];
          const double cx = ra * P.wx[a], cy = ra * P.wy[a], cz = ra * P.wz[a];
          // the wall's surface velocity where the particle touches it: the foot of its
          // centre on the plane (a conveyor's or a turning plane's material point there)
          // (a cell wall's is speed n: no call in the common case)
          const std::array<double, 3> u =
              w.prescribed ? w.surface_velocity({P.x[a] - d * nx, P.y[a] - d * ny, P.z[a] - d * nz})
                           : std::array<double, 3>{w.speed * nx, w.speed * ny, w.speed * nz};
          pw.vx[q] = P.vx[a] - u[0] - (cy * nz - cz * ny);
          pw.vy[q] = P.vy[a] - u[1] - (cz * nx - cx * nz);
          pw.vz[q] = P.vz[a] - u[2] - (cx * ny - cy * nx);
          pw.wrx[q] = P.wx[a] - w.omega[0];
          pw.wry[q] = P.wy[a] - w.omega[1];
          pw.wrz[q] = P.wz[a] - w.omega[2];
          pw.fn[q] = pw.ftx[q] = pw.fty[q] = pw.ftz[q] = 0;
          pw.mx[q] = pw.my[q] = pw.mz[q] = pw.kn[q] = 0;
          SRC[q] = slot[k];
          slot[k] = q + 1;
        }
      }
      chunk_worst[c] = worst;
      // carried history (index -1 of the last step's columns holds zero: a new contact)
      carry(pp, src_pp.data(), q0, q1);
      carry(pw, src_pw.data(), w0, w1);

      // the models, on this chunk's slices (an exception cannot leave the parallel region)
      try {
        pp.view(slice_pp, q0, q1);
        pw.view(slice_pw, w0, w1);
        for (std::size_t m = 0; m < models.size(); ++m) {
          if (q1 > q0) models[m]->compute(slice_pp, history_base[m]);
          if (w1 > w0) models[m]->compute(slice_pw, history_base[m]);
        }
      } catch (...) {
#pragma omp critical(grainlab_force_pass_error)
        if (c < error_chunk) { error_chunk = c; error = std::current_exception(); }
      }

      // loads: gravity, then each pair's load on its i (this chunk's particles, in pair
      // order); the load on j goes into the pair's record (record 0 is "no contact")
      {
        double *__restrict FX = P.fx.data(), *__restrict FY = P.fy.data(),
               *__restrict FZ = P.fz.data(), *__restrict TX = P.tx.data(),
               *__restrict TY = P.ty.data(), *__restrict TZ = P.tz.data();
        for (std::size_t a = a0; a < a1; ++a) {
          const double m = P.mass[a];
          FX[a] = m * gx; FY[a] = m * gy; FZ[a] = m * gz;
          TX[a] = TY[a] = TZ[a] = 0;
        }
        if (EX)
          for (std::size_t a = a0; a < a1; ++a) { FX[a] += EX[a]; FY[a] += EY[a]; FZ[a] += EZ[a]; }
        if (MX)
          for (std::size_t a = a0; a < a1; ++a) { TX[a] += MX[a]; TY[a] += MY[a]; TZ[a] += MZ[a]; }
        const double* __restrict R = XR;
        double* __restrict L = loads.data();
        // the loads on partners in this chunk, summed here in pair order (row a1 - a0:
        // the partners in later chunks, whose loads go through the records instead)
        const std::size_t rows = a1 - a0;
        double within[(kMaxChunk + 1) * 6];
        std::fill(within, within + (rows + 1) * 6, 0.0);
        for (std::uint32_t q = q0; q < q1; ++q) {
          const double nx = pp.nx[q], ny = pp.ny[q], nz = pp.nz[q], fn = pp.fn[q];
          const double ftx = pp.ftx[q], fty = pp.fty[q], ftz = pp.ftz[q];
          // force on i: fn n + ft, on j its opposite; torque on i: -R_i n x ft + m, on j
          // (force -ft at x_j + R_j n): -R_j n x ft - m
          const double fx = fn * nx + ftx, fy = fn * ny + fty, fz = fn * nz + ftz;
          const double cx = ny * ftz - nz * fty, cy = nz * ftx - nx * ftz, cz = nx * fty - ny * ftx;
          const std::uint32_t a = pp.i[q], b = pp.j[q];
          const double ri = R[4 * std::size_t(a) + 3];
          const double rj = R[4 * std::size_t(b) + 3];
          const double tix = -ri * cx + pp.mx[q], tiy = -ri * cy + pp.my[q], tiz = -ri * cz + pp.mz[q];
          const double tjx = -rj * cx - pp.mx[q], tjy = -rj * cy - pp.my[q], tjz = -rj * cz - pp.mz[q];
          // the row's particle (the lower index, this chunk's) takes its load here; the
          // partner's goes into the pair's record
          const bool i_row = a < b;
          const std::uint32_t r = i_row ? a : b;
          FX[r] += i_row ? fx : -fx; FY[r] += i_row ? fy : -fy; FZ[r] += i_row ? fz : -fz;
          TX[r] += i_row ? tix : tjx; TY[r] += i_row ? tiy : tjy; TZ[r] += i_row ? tiz : tjz;
          const double px = i_row ? -fx : fx, py = i_row ? -fy : fy, pz = i_row ? -fz : fz;
          const double qx = i_row ? tjx : tix, qy = i_row ? tjy : tiy, qz = i_row ? tjz : tiz;
          double* o = L + std::size_t(q + 1) * kLoad;  // branch-free: written always
          o[0] = px; o[1] = py; o[2] = pz; o[3] = qx; o[4] = qy; o[5] = qz;
          const std::size_t p = std::size_t(i_row ? b : a) - a0;
          double* w = within + 6 * std::min(p, rows);
          w[0] += px; w[1] += py; w[2] += pz; w[3] += qx; w[4] += qy; w[5] += qz;
        }
        for (std::size_t a = a0; a < a1; ++a) {
          const double* w = within + 6 * (a - a0);
          FX[a] += w[0]; FY[a] += w[1]; FZ[a] += w[2];
          TX[a] += w[3]; TY[a] += w[4]; TZ[a] += w[5];
        }
      }
    };
    for (std::size_t c = tail; c < c_hi; ++c) {
      contact_work(c);
      if (gather_from[c] >= tail) gather(c, trouble, tid, 0);
    }
    if (views_on && tid + 1 < nt) post_loads(tid + 1);
    if (handed_over) hand_over[tid].done.store(pass, std::memory_order_release);
    for (std::size_t c = c_lo; c < tail; ++c) {
      contact_work(c);
      if (gather_from[c] >= c_lo) gather(c, trouble, tid, 0);
    }
    // the rest: this thread's tail chunks that need its head, and the chunks that need
    // the previous thread's tail
    if (handed_over) {
      if (tid > 0 && need[tid] < c_lo) wait(hand_over[tid - 1].done);
    } else {
      const double t0 = omp_get_wtime();
#pragma omp barrier
      waited += omp_get_wtime() - t0;
    }
    // (a chunk that gathers from before c_lo takes those loads from the mailbox)
    const std::uint32_t kcut = views_on && tid > 0 ? pst[c_lo * chunk] : 0;
    for (std::size_t c = tail; c < c_hi; ++c)
      if (gather_from[c] < tail) gather(c, trouble, tid, gather_from[c] < c_lo ? kcut : 0);
    for (std::size_t c = c_lo; c < tail; ++c)
      if (gather_from[c] < c_lo) gather(c, trouble, tid, kcut);
    if (trouble) {
#pragma omp atomic
      scanned_trouble |= trouble;
    }
    split.record(tid, omp_get_wtime() - t_start - waited);  // busy, not waiting
  }
  if (wrong_team)
    throw RunError("force pass: OpenMP gave a team other than the " + std::to_string(nt) +
                   " threads asked for (a nested parallel region?)");
  if (error) std::rethrow_exception(error);
  if (drift) {
    ++stats.deferred_drifts;
    double worst = 0;
    for (double d : thread_disp) worst = std::max(worst, d);
    max_disp = std::sqrt(worst);
  }
  drift_bound = -1;  // the next step's bound: from a pass that kicked every particle
  if (kick) {
    double fastest = 0;
    for (std::size_t c = 0; c < chunks; ++c) fastest = std::max(fastest, chunk_speed[c]);
    drift_bound = max_disp + s.dt * std::sqrt(fastest);
    drift_bound_dt = s.dt;
  }
  if (views_possible) boundary_way.record(omp_get_wtime() - pass_start);
  pp.n = count_pp[chunks];
  pw.n = count_pw[chunks];
  bind_batches();
  split.adapt();

  worst_overlap = 0;
  for (std::size_t c = 0; c < chunks; ++c) worst_overlap = std::max(worst_overlap, chunk_worst[c]);
  if (kick) {  // in chunk order from zero, as kinetic_energy() adds its blocks
    kicked_energy = std::accumulate(chunk_energy.begin(), chunk_energy.end(), 0.0);
    kicked_energy_step = s.step;
  }
  stats.contacts = pp.n;
  stats.wall_contacts = pw.n;
  // Wall loads: a serial sum in pair order (few thousand contacts; deterministic).
  for (auto& w : s.walls.list) { w.force = {0, 0, 0}; w.contacts = 0; }
  for (std::size_t q = 0; q < pw.n; ++q) {
    Wall& w = s.walls.list[pw.j[q]];
    w.force[0] -= pw.fn[q] * pw.nx[q] + pw.ftx[q];
    w.force[1] -= pw.fn[q] * pw.ny[q] + pw.fty[q];
    w.force[2] -= pw.fn[q] * pw.nz[q] + pw.ftz[q];
    ++w.contacts;
  }
}

}  // namespace grainlab
