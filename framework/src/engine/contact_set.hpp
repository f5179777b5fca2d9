#pragma once
// The engine's pair storage: Verlet candidates (rebuilt with the neighbour list) and the
// compact set of touching pairs (rewritten every step) that a ContactBatch spans.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <type_traits>
#include <vector>

#include "grainlab/contact_batch.hpp"

namespace grainlab::detail {

inline constexpr std::uint32_t kNoParticle = 0xffffffffu;

// Verlet candidates in CSR by particle: row a lists a's partners (particle pairs: the
// partners of higher index, ascending; walls: ascending). A particle pair's roles i and j
// (what the contact models see) go by global id, so a spatial re-sort never swaps them;
// its row is the lower index of the two, so every pair a chunk of particles is partner
// in lies in that chunk's rows or earlier ones. slot[k] is 1 + the pair's position in
// the last force pass's contact set, 0 if it did not touch: how a contact finds its
// history and how the gather finds a pair's loads.
struct Candidates {
  std::vector<std::uint32_t> start{0};  // particles + 1
  std::vector<std::uint32_t> i;         // role i (lower id); for walls, the row's particle
  std::vector<std::uint32_t> j;         // role j (higher id), or wall index
  std::vector<std::uint16_t> pair_type;
  std::vector<std::uint32_t> slot;
  std::size_t size() const { return j.size(); }
  // a particle pair's row and its other particle
  std::uint32_t row(std::size_t k) const { return std::min(i[k], j[k]); }
  std::uint32_t partner(std::size_t k) const { return std::max(i[k], j[k]); }
  // the particle pair (a, b) in these roles, or -1
  long find(std::uint32_t a, std::uint32_t b) const {
    const std::uint32_t r = std::min(a, b);
    for (std::uint32_t k = start[r]; k < start[r + 1]; ++k)
      if (i[k] == a && j[k] == b) return k;
    return -1;
  }
  // the wall candidate of particle a with wall w, or -1
  long find_wall(std::uint32_t a, std::uint32_t w) const {
    for (std::uint32_t k = start[a]; k < start[a + 1]; ++k)
      if (j[k] == w) return k;
    return -1;
  }
};

// The touching pairs of the last force pass, in candidate order. Capacity is kept at
// least the candidate count, so a step never allocates. History is double-buffered:
// `hist` holds this step's springs; the pass reads the last step's from `hist_prev`
// (indexed by the last step's order, with a zero at index -1 for "new contact").
//
// All columns live in one arena, each starting at its own cache-line offset within a
// page: separately allocated columns of equal size all start at the same page offset, so
// the ~30 streams of the pair loops would fight over the same L1 sets (measured: the
// force pass ran 1.5 x slower that way).
class ContactSet {
 public:
  std::size_t n = 0;
  std::uint32_t *i = nullptr, *j = nullptr;
  std::uint16_t* pair_type = nullptr;
  double *nx = nullptr, *ny = nullptr, *nz = nullptr, *overlap = nullptr, *reff = nullptr,
         *meff = nullptr, *vx = nullptr, *vy = nullptr, *vz = nullptr, *wrx = nullptr,
         *wry = nullptr, *wrz = nullptr;
  double *fn = nullptr, *ftx = nullptr, *fty = nullptr, *ftz = nullptr, *mx = nullptr,
         *my = nullptr, *mz = nullptr, *kn = nullptr;
  std::vector<double*> hist, hist_prev;  // [column] -> pair

  std::size_t capacity() const { return cap_; }
  std::size_t bytes() const { return arena_ ? arena_bytes_ : 0; }  // the arena's size
  std::size_t columns() const { return hist.size(); }

  // Holds at least `cap` pairs and exactly `columns` history columns; keeps the pairs
  // [0, n) and the history columns both layouts share. Grows to an eighth more than asked:
  // the candidate count creeps up a little at many rebuilds, and each relayout zero-fills
  // the whole arena on one thread (measured: 4 % of a 2-thread bench run in memset and
  // page faults while the other thread waited; with the eighth, the bench's 5,000 steps
  // never relayout after the first build).
  void reserve(std::size_t cap, std::size_t columns) {
    if (cap <= cap_ && columns == hist.size() && arena_) return;
    std::vector<int> same(columns);
    for (std::size_t c = 0; c < columns; ++c) same[c] = c < hist.size() ? int(c) : -1;
    relayout(cap > cap_ ? std::max(cap + cap / 8, cap_ + cap_ / 8) : cap_, same);
  }
  // New history columns: column c takes old column from[c] (-1: zeros).
  void remap_history(const std::vector<int>& from) { relayout(cap_, from); }

  void swap_history() { hist.swap(hist_prev); }

  // Points `b` at pairs [q0, q1). Reuses b.history's storage: slicing does not allocate.
  void view(ContactBatch& b, std::size_t q0, std::size_t q1) const {
    const std::size_t m = q1 - q0;
    b.n = m;
    b.i = {i + q0, m}; b.j = {j + q0, m}; b.pair_type = {pair_type + q0, m};
    b.nx = {nx + q0, m}; b.ny = {ny + q0, m}; b.nz = {nz + q0, m};
    b.overlap = {overlap + q0, m}; b.reff = {reff + q0, m}; b.meff = {meff + q0, m};
    b.vx = {vx + q0, m}; b.vy = {vy + q0, m}; b.vz = {vz + q0, m};
    b.wrx = {wrx + q0, m}; b.wry = {wry + q0, m}; b.wrz = {wrz + q0, m};
    b.fn = {fn + q0, m}; b.ftx = {ftx + q0, m}; b.fty = {fty + q0, m}; b.ftz = {ftz + q0, m};
    b.mx = {mx + q0, m}; b.my = {my + q0, m}; b.mz = {mz + q0, m}; b.kn = {kn + q0, m};
    b.history.resize(hist.size());
    for (std::size_t c = 0; c < hist.size(); ++c) b.history[c] = {hist[c] + q0, m};
  }

 private:
  std::size_t cap_ = 0, arena_bytes_ = 0;
  std::unique_ptr<std::byte[]> arena_;

  static constexpr double* ContactSet::*kGeometryAndOutputs[20] = {
      &ContactSet::nx,  &ContactSet::ny,  &ContactSet::nz,  &ContactSet::overlap,
      &ContactSet::reff, &ContactSet::meff, &ContactSet::vx,  &ContactSet::vy,
      &ContactSet::vz,  &ContactSet::wrx, &ContactSet::wry, &ContactSet::wrz,
      &ContactSet::fn,  &ContactSet::ftx, &ContactSet::fty, &ContactSet::ftz,
      &ContactSet::mx,  &ContactSet::my,  &ContactSet::mz,  &ContactSet::kn};

  void relayout(std::size_t cap, const std::vector<int>& from) {
    constexpr std::size_t kPage = 4096, kLine = 64, kGeo = 20;
    const std::size_t ncol = from.size();
    // column sizes in bytes: i, j, pair_type, 20 doubles, 2 x ncol history (+1 leading 0)
    std::vector<std::size_t> bytes = {4 * cap, 4 * cap, 2 * cap};
    for (std::size_t c = 0; c < kGeo; ++c) bytes.push_back(8 * cap);
    for (std::size_t c = 0; c < 2 * ncol; ++c) bytes.push_back(8 * (cap + 1));
    std::vector<std::size_t> at(bytes.size());
    std::size_t cursor = 0;
    for (std::size_t c = 0; c < bytes.size(); ++c) {
      at[c] = cursor;
      cursor += (bytes[c] + kPage - 1) / kPage * kPage + kLine;
    }
    // Not zero-filled: a page is touched only once pairs reach it (zero-filling faulted in
    // all of the bench scene's 17 MB at the first build, 50 ms of a 190 ms start in this
    // VM, though the contacts fill only a third of it: the capacity follows the
    // candidates). Nothing reads a pair at or beyond n but the leading zeros set below.
    auto arena = std::make_unique_for_overwrite<std::byte[]>(cursor + kLine);
    std::byte* base = arena.get();
    base += (kLine - reinterpret_cast<std::uintptr_t>(base) % kLine) % kLine;
    auto col = [&](std::size_t c) { return base + at[c]; };
    const std::size_t keep = std::min(n, cap);
    auto move_col = [&](auto* old, std::byte* to) {
      using T = std::remove_pointer_t<decltype(old)>;
      T* p = reinterpret_cast<T*>(to);
      if (old) std::copy(old, old + keep, p);
      return p;
    };
    i = move_col(i, col(0));
    j = move_col(j, col(1));
    pair_type = move_col(pair_type, col(2));
    for (std::size_t c = 0; c < kGeo; ++c)
      this->*kGeometryAndOutputs[c] = move_col(this->*kGeometryAndOutputs[c], col(3 + c));
    std::vector<double*> h(ncol), hp(ncol);
    for (std::size_t c = 0; c < ncol; ++c) {
      h[c] = reinterpret_cast<double*>(col(3 + kGeo + 2 * c)) + 1;
      hp[c] = reinterpret_cast<double*>(col(4 + kGeo + 2 * c)) + 1;
      h[c][-1] = hp[c][-1] = 0.0;  // "no history": what a new contact's index -1 reads
      if (from[c] >= 0 && std::size_t(from[c]) < hist.size())
        std::copy(hist[from[c]], hist[from[c]] + keep, h[c]);
      else
        std::fill(h[c], h[c] + keep, 0.0);
    }
    hist.swap(h);
    hist_prev.swap(hp);
    arena_ = std::move(arena);
    arena_bytes_ = cursor + kLine;
    cap_ = cap;
    n = keep;
  }
};

}  // namespace grainlab::detail
