#pragma once
// The DEM engine's private state, shared by its source files:
//   neighbour_list.cpp  linked cells, spatial sort, Verlet candidates, history carry-over
//   force_pass.cpp      per step: contact detection, models, force gather
//   pair_detect.cpp     the contact test's inner loop at each vector level
//   pair_geometry.cpp   the contacts' geometry at each vector level
//   particle_records.cpp  the records those read, packed at each vector level
//   particle_steps.cpp  the kick, the drift and the finiteness test at each vector level
//   cell_search.cpp     the neighbour search's inner loop at each vector level
//   dem_engine.cpp      integration, health checks, checkpoints, the public API
#include <atomic>
#include <bit>
#include <cmath>
#include <exception>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "boundary_choice.hpp"
#include "cell_search.hpp"
#include "contact_set.hpp"
#include "pair_detect.hpp"
#include "pair_geometry.hpp"
#include "particle_records.hpp"
#include "particle_steps.hpp"
#include "scratch_vector.hpp"
#include "thread_views.hpp"
#include "work_split.hpp"
#include "grainlab/dem_engine.hpp"

namespace grainlab {

namespace detail {
// A thread's words to its neighbours in the force pass (force_pass.cpp), each the number
// of the pass it holds for, each on its own cache line.
struct HandOver {
  alignas(64) std::atomic<std::uint64_t> packed{0};   // its particles' records are written
  alignas(64) std::atomic<std::uint64_t> counted{0};  // its chunks' contact starts are final
  alignas(64) std::atomic<std::uint64_t> done{0};     // the tail the next thread needs is done
};
}  // namespace detail

struct DemEngine::Impl {
  SimState& s;
  EngineOptions opt;
  EngineStats stats;
  std::vector<ContactModel*> models;
  std::vector<std::size_t> history_base;
  std::vector<std::string> history_names;  // column names, for carrying over between stages
  std::size_t history_columns = 0;

  detail::Candidates pp_cand, pw_cand;  // Verlet list: particle pairs, particle-wall pairs
  detail::ContactSet pp, pw;            // touching pairs of the last force pass
  // pairs in which a particle is the partner (not the row) and whose row is in another
  // chunk, as a CSR of candidate indices (ascending: fixed order); pj_owner[e] is that
  // particle
  std::vector<std::uint32_t> pj_start, pj_list, pj_owner;
  // per chunk: the lowest chunk holding a pair whose j is in it. A thread that did the
  // contact work of chunks [gather_from[c], c] itself can gather chunk c at once, while
  // its loads are still in cache (force_pass.cpp).
  std::vector<std::uint32_t> gather_from;
  // per chunk: the highest chunk holding a partner of its rows (whose records its pairs read)
  std::vector<std::uint32_t> reach;
  std::vector<std::vector<std::uint32_t>> found;  // the build's per-thread search buffers
  std::vector<std::vector<std::uint32_t>> pj_count;    // per thread: its pairs by partner
  std::vector<std::vector<std::uint32_t>> wall_found;  // per thread: its wall candidates
  detail::RunSearch run_search;   // the search's inner loop at this CPU's vector level
  detail::DetectPairs detect_pairs;  // the force pass's contact test, likewise
  detail::PairGeometry pair_geometry;  // and its contacts' geometry
  detail::PackParticles pack_particles;  // and the particle records they read
  detail::ParticleSteps steps;  // the per-particle loops (kick, drift, the finiteness test)
  std::vector<double> cell_cols;  // the build's x, y, z, r columns in cell order
  std::vector<std::uint32_t> cell_top;  // the build's highest particle index per cell
  std::vector<double> x0, y0, z0;  // positions at the last build
  std::vector<double> wall_offset0;  // wall offsets at the last build
  std::vector<std::array<double, 3>> wall_n0, wall_point0;  // and their planes (checkpoints)
  bool need_build = true;
  bool no_sort_once = false;  // the next build keeps the order (a checkpoint's list rebuilt)
  std::int64_t builds_since_sort = 0;
  double max_disp = 0;  // largest particle displacement since the last build
  // A step's first half kick and drift, deferred to its force pass: each thread kicks and
  // drifts its own particles just before it packs them, so the step has no pass (and no
  // fork and join) of its own for them. The neighbour check before the pass then decides
  // from drift_bound, the largest displacement at the last force pass with the final kick
  // plus dt times the largest speed its particles' next half kick gives them (found as it
  // kicked them); when that reaches the check's limit the kick and drift are done at once
  // (drift_now) and the check made on the particles, as without the deferral. The same
  // decisions, so the same bits. Only for a caller that changes nothing of the particles
  // between that pass and the next (DemEngine::initial_integrate).
  bool drift_deferred = false;
  double drift_bound = -1;     // m; < 0: none (the last pass did not kick, or a build since)
  double drift_bound_dt = 0;   // the step it holds for
  std::vector<double> chunk_speed;  // per chunk: the largest |v + h a|^2 after the final kick
  std::vector<double> thread_disp;  // per thread: its deferred drift's largest squared displacement
  void drift_now();  // the deferred kick and drift, if one is pending
  double rmax = 0, rmin = 0;
  double worst_overlap = 0;

  // ---- per-step work arrays of the force pass (see force_pass.cpp) ----
  // The pass works on fixed chunks of `chunk` particles: everything a chunk computes is
  // serial inside it and chunks do not share outputs, so the result is the same for any
  // thread count. The size follows the particle count alone (chunk_for), never the
  // threads: 64 for small scenes, so that two threads still share them out, up to 512 for
  // large ones, where a chunk holds more of its pairs' partners (their loads need no
  // record and no gather) and there are fewer chunks to hand over (measured on the bench
  // scene, 18k particles: 512 gave 1.11 x the loop throughput of 64 on one thread,
  // 1.08-1.10 x on two; 1024 was slower on two threads).
  static constexpr std::size_t kMinChunk = 64, kMaxChunk = 512;
  static_assert(std::has_single_bit(kMinChunk) && std::has_single_bit(kMaxChunk),
                "chunk_of finds a particle's chunk by a shift");
  static std::size_t chunk_for(std::size_t n) {
    std::size_t c = kMinChunk;
    while (c < kMaxChunk && n / (2 * c) >= 32) c *= 2;  // at least 32 chunks
    return c;
  }
  std::size_t chunk = kMinChunk;  // set at each build, from the particle count
  // a particle's chunk: a shift, not a division (chunk is a power of two)
  std::size_t chunk_of(std::size_t a) const { return a >> std::countr_zero(chunk); }
  static constexpr int kPart = 8;  // per-particle record for the contact pass (v, m, w: 64 B)
  static constexpr int kLoad = 6;   // per-pair record of the load on j
  // (scratch: written in the pass before it is read; see scratch_vector.hpp)
  detail::ScratchVector<double> xr;  // x, y, z, r per particle (detection, contact pass)
  detail::ScratchVector<double> pk;  // kPart doubles per particle (positions: xr)
  detail::ScratchVector<std::uint32_t> touch_pp, touch_pw;  // touching candidates, per chunk range
  std::vector<std::uint32_t> count_pp, count_pw;  // per chunk, then its first contact
  detail::ScratchVector<std::uint32_t> src_pp, src_pw;  // per contact: 1 + its last-step place
  detail::ScratchVector<double> loads;  // kLoad per contact, after a zero record at 0
  std::vector<double> chunk_worst;  // largest overlap fraction per chunk
  // the kinetic energy per chunk as the fused pass kicked it, and their sum with the step
  // it holds for (-1: none since; see DemEngine::kinetic_energy_after_kick)
  std::vector<double> chunk_energy;
  double kicked_energy = 0;
  std::int64_t kicked_energy_step = -1;
  // the hand-over between threads (force_pass.cpp, plan_hand_over)
  detail::WorkSplit split;  // the threads' ranges of chunks
  std::vector<std::size_t> need, tail_from;
  bool handed_over = false;
  std::uint64_t passes = 0;
  std::size_t hand_over_slots = 0;
  std::unique_ptr<detail::HandOver[]> hand_over;
  // the records and loads the threads hand each other across their boundaries
  // (thread_views.hpp): plan_views says whether this pass can use them (views_possible)
  // and whether it does (views_on: as boundary_way chooses, boundary_choice.hpp)
  bool views_possible = false, views_on = false;
  detail::BoundaryChoice boundary_way;
  std::vector<detail::ThreadView<4, kPart>> views;        // per thread
  std::vector<detail::LineScratch<double>> mailbox;       // per thread: the loads it receives
  std::vector<std::uint32_t> mail_start;                  // per chunk: its first mailbox entry
  std::vector<std::size_t> view_top;                      // per thread: its view's end, in chunks

  Impl(SimState& st, EngineOptions o)
      : s(st),
        opt(o),
        run_search(detail::run_search_for(simd_level())),
        detect_pairs(detail::detect_pairs_for(simd_level())),
        pair_geometry(detail::pair_geometry_for(simd_level())),
        pack_particles(detail::pack_particles_for(simd_level())),
        steps(detail::particle_steps_for(simd_level())) {}

  // neighbour_list.cpp
  void build();
  void carry_history(const std::vector<std::uint32_t>* order);
  void reserve_pair_storage();
  void index_gather_sources();

  // the list for the current particles, built if they changed (before a force pass)
  void ensure_list() {
    if (need_build || pp_cand.start.size() != s.particles.size() + 1) build();  // (drifts first)
  }

  // force_pass.cpp
  // kick: and the final half kick (compute_forces_and_kick); scan: and the health scan's
  // tests on each kicked particle, their verdict in scanned_trouble
  void forces(bool kick = false, bool scan = false);
  int scanned_trouble = 0;
  // The health scan's tests on particles [a0, a1) (check_health; the fused force pass runs
  // them on each chunk once kicked): a non-finite state, or beyond one of its candidate
  // walls by more than the margin. Two flat loops (a test per particle inside the kick
  // loop was 3 % slower). Needs the wall candidates of the current particles.
  int unhealthy(std::size_t a0, std::size_t a1) const;
  double escape_margin() const { return opt.escape_margin > 0 ? opt.escape_margin : 4 * rmax; }
  void bind_batches();
  void plan_hand_over(std::size_t chunks, std::size_t nt);
  void plan_views(std::size_t chunks, std::size_t nt);
  // The particles [first, last) thread t of a team of nt integrates, packs and checks:
  // those of its chunks in the force pass, so a particle's arrays stay in one core's
  // cache (a line the other core wrote last costs a transfer: the second thread packed
  // at half the first one's speed while the two loops split the particles differently).
  std::pair<std::size_t, std::size_t> particles_of(std::size_t t, std::size_t nt) const;
  // the calling thread's, inside a parallel region
  std::pair<std::size_t, std::size_t> own_particles() const;

  // dem_engine.cpp
  void half_kick();
  void rebuild_saved_list(const json& build_record);
  // defer: the caller's promise that nothing has changed the particles since the last force
  // pass and that only update_neighbours comes before the next (the deferral above)
  void kick_and_drift(bool defer);
  void kick_and_drift_now();
  std::size_t declare_models(std::vector<ContactModel*> m);
};

namespace detail {
// The kinetic energy (translational + rotational) of particles [a0, a1), summed in index
// order: the one expression of DemEngine::kinetic_energy's blocks and the fused force
// pass's chunks, so both give the same bits.
inline double kinetic_energy_of(const Particles& P, std::size_t a0, std::size_t a1) {
  double e = 0;
  for (std::size_t a = a0; a < a1; ++a)
    e += 0.5 * P.mass[a] * (P.vx[a] * P.vx[a] + P.vy[a] * P.vy[a] + P.vz[a] * P.vz[a]) +
         0.5 * P.inertia[a] * (P.wx[a] * P.wx[a] + P.wy[a] * P.wy[a] + P.wz[a] * P.wz[a]);
  return e;
}

}  // namespace detail

inline int DemEngine::Impl::unhealthy(std::size_t a0, std::size_t a1) const {
  const Particles& P = s.particles;
  int bad = steps.non_finite(P, a0, a1);
  const double margin = escape_margin();
  for (std::uint32_t k = pw_cand.start[a0]; k < pw_cand.start[a1]; ++k) {
    const std::uint32_t a = pw_cand.i[k];
    const Wall& w = s.walls.list[pw_cand.j[k]];
    bad |= int(w.n[0] * P.x[a] + w.n[1] * P.y[a] + w.n[2] * P.z[a] - w.offset < -margin);
  }
  return bad;
}

}  // namespace grainlab
