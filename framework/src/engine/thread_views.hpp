#pragma once
// What the force pass's threads hand each other across the boundary between their ranges
// (force_pass.cpp), as MPI codes hand over ghost atoms: in blocks written with streaming
// (non-temporal) stores, which leave no copy in the writer's caches.
//
// Why: a cache line that one core wrote and the other read costs both of them a transfer,
// and on a virtual machine whose two CPUs are far apart (build/bin/core_to_core, about
// 200 ns a line one way) the boundary's 1,850-2,400 lines a step cost about 100 us, 14 %
// of a two-thread step on the bench scene. A line written with streaming stores costs its
// writer about 1 ns and goes to memory, where the reader finds it without taking it from
// the other core (docs/performance.md). Where the cores are near, the shared arrays are
// faster; the pass measures which way to use (boundary_choice.hpp).
//
//   ThreadView  a thread's own copy of the particle records its pairs read: its range,
//               packed by itself, and the head of the next thread's range (the partners
//               its last rows reach), streamed in by that thread. So no thread reads the
//               records another thread writes, and none writes a line another one holds.
//   mailbox     the loads of the pairs across the boundary on their partners, streamed
//               by the thread that did the pairs, in the order the next thread's gather
//               adds them (its slots and load records stay in its own caches).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <new>

#if defined(__x86_64__)
#include <emmintrin.h>
#endif

namespace grainlab::detail {

// An uninitialised array on 64-byte lines (a streamed line is written whole), grown
// without copying: scratch, written before it is read.
template <class T>
class LineScratch {
 public:
  T* data() { return p_.get(); }
  const T* data() const { return p_.get(); }
  std::size_t capacity() const { return cap_; }
  // room for n; a quarter more when it grows, so a moving split does not reallocate each pass
  void fit(std::size_t n) {
    if (n <= cap_) return;
    const std::size_t c = n + n / 4;
    const std::size_t bytes = (c * sizeof(T) + 63) / 64 * 64;
    T* q = static_cast<T*>(std::aligned_alloc(64, bytes));
    if (!q) throw std::bad_alloc();
    p_.reset(q);
    cap_ = c;
  }

 private:
  struct Free { void operator()(T* q) const { std::free(q); } };
  std::unique_ptr<T, Free> p_;
  std::size_t cap_ = 0;
};

// dst[0, count) = src[0, count) with streaming stores; dst on 16 bytes, count even. The
// caller fences (stream_fence) before it tells the reader.
inline void stream_copy(double* __restrict dst, const double* __restrict src, std::size_t count) {
#if defined(__x86_64__)
  for (std::size_t k = 0; k < count; k += 2) _mm_stream_pd(dst + k, _mm_loadu_pd(src + k));
#else
  for (std::size_t k = 0; k < count; ++k) dst[k] = src[k];
#endif
}

// Reads p[0, count) a line at a time, in order: the streamed lines come from memory at the
// prefetchers' pace, not one scattered miss at a time later.
inline void warm_lines(const double* p, std::size_t count) {
  double sum = 0;
  for (std::size_t k = 0; k < count; k += 8) sum += p[k];
  asm volatile("" : : "x"(sum));
}

inline void stream_fence() {
#if defined(__x86_64__)
  _mm_sfence();
#endif
}

// Records of particles [v0, v1) (kXr and kPk doubles each), indexed by particle: base
// pointers shifted by v0, so the kernels index them as they index the shared arrays.
template <int kXr, int kPk>
struct ThreadView {
  // p - k as an address (the kernels only touch [v0, v1) through it)
  static double* shifted(double* p, std::size_t k) {
    return reinterpret_cast<double*>(reinterpret_cast<std::uintptr_t>(p) - k * sizeof(double));
  }
  LineScratch<double> xr_store, pk_store;
  std::size_t v0 = 0, v1 = 0;
  void place(std::size_t lo, std::size_t hi) {
    v0 = lo;
    v1 = hi;
    xr_store.fit(kXr * (hi - lo));
    pk_store.fit(kPk * (hi - lo));
  }
  double* xr() { return shifted(xr_store.data(), kXr * v0); }
  double* pk() { return shifted(pk_store.data(), kPk * v0); }
  std::size_t bytes() const { return (xr_store.capacity() + pk_store.capacity()) * sizeof(double); }
};

}  // namespace grainlab::detail
