#pragma once
// A vector whose resize leaves new elements default-initialised (for double and integers:
// unwritten), for the force pass's scratch arrays, which are written before they are read.
// Zero-filling them at the first build faulted in pages the pairs never reach: their
// sizes follow the candidates, 2.7 x the contacts on the bench scene.
#include <memory>
#include <new>
#include <utility>
#include <vector>

namespace grainlab::detail {

template <class T>
struct DefaultInitAllocator : std::allocator<T> {
  template <class U>
  struct rebind { using other = DefaultInitAllocator<U>; };
  DefaultInitAllocator() = default;
  template <class U>
  DefaultInitAllocator(const DefaultInitAllocator<U>&) noexcept {}
  template <class U>
  void construct(U* p) noexcept(noexcept(::new (static_cast<void*>(p)) U)) {
    ::new (static_cast<void*>(p)) U;  // default-initialised: no zero
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};

template <class T>
using ScratchVector = std::vector<T, DefaultInitAllocator<T>>;

}  // namespace grainlab::detail
