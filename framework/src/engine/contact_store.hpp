#pragma once
// Flat storage behind a ContactBatch: identity, geometry, outputs and history columns of
// every candidate pair. Rebuilt with the neighbour list; history is carried over by key.
#include <cstdint>
#include <vector>

#include "grainlab/contact_batch.hpp"

namespace grainlab::detail {

struct ContactStore {
  std::vector<std::uint32_t> i, j;
  std::vector<std::uint16_t> pair_type;
  std::vector<std::uint64_t> key;  // (id_i << 32) | id_j, or (id_i << 32) | wall
  std::vector<double> nx, ny, nz, overlap, reff, meff, vx, vy, vz, wrx, wry, wrz;
  std::vector<double> fn, ftx, fty, ftz, mx, my, mz, kn;
  std::vector<std::vector<double>> history;  // [column][pair]
  std::vector<std::uint8_t> touch;           // touching at the last geometry pass
  std::vector<std::uint32_t> active;         // indices of the touching pairs, ascending

  std::size_t size() const { return i.size(); }

  void resize(std::size_t n, std::size_t history_columns) {
    i.resize(n); j.resize(n); pair_type.resize(n); key.resize(n);
    for (auto* v : geometry_and_outputs()) v->assign(n, 0.0);
    history.resize(history_columns);
    for (auto& h : history) h.assign(n, 0.0);
    touch.assign(n, 0);
    active.clear();
  }

  // A pair that stops touching releases its springs.
  void release(std::size_t k) {
    touch[k] = 0;
    for (auto& h : history) h[k] = 0.0;
  }

  void list_active() {
    // branch-free: write every index, advance only past the touching ones
    const std::size_t n = touch.size();
    active.resize(n + 1);
    std::uint32_t* a = active.data();
    const std::uint8_t* t = touch.data();
    std::size_t c = 0;
    for (std::size_t k = 0; k < n; ++k) {
      a[c] = static_cast<std::uint32_t>(k);
      c += t[k];
    }
    active.resize(c);
  }

  std::vector<std::vector<double>*> geometry_and_outputs() {
    return {&nx, &ny, &nz, &overlap, &reff, &meff, &vx, &vy, &vz, &wrx, &wry, &wrz,
            &fn, &ftx, &fty, &ftz, &mx, &my, &mz, &kn};
  }

  // Points a batch at this storage (spans stay valid until the next resize).
  void bind(ContactBatch& b) {
    b.n = size();
    b.i = i; b.j = j; b.pair_type = pair_type;
    b.nx = nx; b.ny = ny; b.nz = nz; b.overlap = overlap; b.reff = reff; b.meff = meff;
    b.vx = vx; b.vy = vy; b.vz = vz; b.wrx = wrx; b.wry = wry; b.wrz = wrz;
    b.fn = fn; b.ftx = ftx; b.fty = fty; b.ftz = ftz; b.mx = mx; b.my = my; b.mz = mz;
    b.kn = kn;
    b.active = active;
    b.history.clear();
    for (auto& h : history) b.history.emplace_back(h);
  }
};

}  // namespace grainlab::detail
