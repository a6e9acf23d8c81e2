// A std::vector whose resize leaves new trivial elements unwritten (default-initialized, not
// zeroed), for scratch that every use writes before it reads. Sized for the worst case, such an
// array costs resident memory only where the code writes: the kernel maps a page at its first
// write (ContactWorkspace: per-candidate arrays of which an evaluation fills the touching part).
#pragma once

#include <memory>
#include <new>
#include <utility>
#include <vector>

namespace depostress {

template <class T, class Base = std::allocator<T>>
struct DefaultInitAllocator : Base {
  using Base::Base;
  template <class U>
  struct rebind {
    using other = DefaultInitAllocator<U, typename std::allocator_traits<Base>::template rebind_alloc<U>>;
  };
  template <class U>
  void construct(U* p) noexcept(noexcept(::new (static_cast<void*>(p)) U)) {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    std::allocator_traits<Base>::construct(static_cast<Base&>(*this), p, std::forward<Args>(args)...);
  }
};

template <class T>
using ScratchVector = std::vector<T, DefaultInitAllocator<T>>;

// Sizes scratch to n elements without copying what it held (nothing in it is kept): an array that
// must grow is emptied first and given a quarter more room than n, so a pile gathering candidates
// regrows it seldom (each regrowth leaves the old block free in the heap).
template <class V>
void size_scratch(V& v, std::size_t n) {
  if (n > v.capacity()) {
    v.clear();
    v.reserve(n + n / 4);
  }
  v.resize(n);
}

}  // namespace depostress
