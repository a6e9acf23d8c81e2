// Arrays sized per pair candidate (the neighbour list, the bond flags, the evaluation's scratch):
// a std::vector whose blocks of 2 MiB and more are mapped from the kernel on their own (aligned
// to 2 MiB and advised for transparent huge pages, as common/huge_page_allocation.cpp does for
// the heap's large blocks) and handed back to it when freed, and whose resize leaves trivial
// elements unwritten (default-initialized, not zeroed). Such an array costs resident memory only
// where the code writes (the kernel maps a page at its first write), and an array that grows
// leaves no freed block resident in the heap behind: from the heap (malloc keeps blocks below
// 64 MiB for reuse, common/allocator_tuning.cpp), the old blocks of every growth stayed resident,
// 150-300 B per particle by t = 0.3 s of the landing stream (verification/benchmarks/RESULTS.md,
// "Memory per particle").
#pragma once

#include <sys/mman.h>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <new>
#include <utility>
#include <vector>

namespace depostress {

namespace paged_detail {

constexpr std::size_t kHugePage = std::size_t{2} << 20;

inline std::size_t mapped_bytes(std::size_t bytes) { return (bytes + kHugePage - 1) / kHugePage * kHugePage; }

// A 2 MiB-aligned private mapping of mapped_bytes(bytes): mapped one huge page longer, the
// unaligned ends unmapped again.
inline void* map(std::size_t bytes) {
  const std::size_t size = mapped_bytes(bytes);
  void* p = mmap(nullptr, size + kHugePage, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (p == MAP_FAILED) throw std::bad_alloc();
  const auto base = reinterpret_cast<std::uintptr_t>(p);
  const std::uintptr_t aligned = (base + kHugePage - 1) / kHugePage * kHugePage;
  if (aligned > base) munmap(p, aligned - base);
  if (const std::size_t tail = base + size + kHugePage - (aligned + size)) munmap(reinterpret_cast<void*>(aligned + size), tail);
  madvise(reinterpret_cast<void*>(aligned), size, MADV_HUGEPAGE);  // a hint: failure changes nothing but speed
  return reinterpret_cast<void*>(aligned);
}

}  // namespace paged_detail

template <class T>
struct PagedAllocator {
  using value_type = T;
  PagedAllocator() = default;
  template <class U>
  PagedAllocator(const PagedAllocator<U>&) noexcept {}

  T* allocate(std::size_t n) {
    const std::size_t bytes = n * sizeof(T);
    if (bytes < paged_detail::kHugePage) return static_cast<T*>(::operator new(bytes));
    return static_cast<T*>(paged_detail::map(bytes));
  }
  void deallocate(T* p, std::size_t n) noexcept {
    const std::size_t bytes = n * sizeof(T);
    if (bytes < paged_detail::kHugePage) ::operator delete(p);
    else munmap(p, paged_detail::mapped_bytes(bytes));
  }
  template <class U>
  void construct(U* p) noexcept(noexcept(::new (static_cast<void*>(p)) U)) {
    ::new (static_cast<void*>(p)) U;  // default-initialized: a trivial element stays unwritten
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
  template <class U>
  bool operator==(const PagedAllocator<U>&) const noexcept { return true; }
};

template <class T>
using PagedVector = std::vector<T, PagedAllocator<T>>;

// Room for n elements in an array whose contents are about to be rewritten (nothing in it is
// kept): one that must grow is emptied first (nothing copied) and given a quarter more room than
// n, so a pile gathering candidates regrows its arrays seldom (grown to the exact need, as resize
// and assign do from an empty vector, they were regrown at almost every rebuild).
template <class V>
void reserve_room(V& v, std::size_t n) {
  if (n > v.capacity()) {
    V().swap(v);  // the old block goes first
    v.reserve(n + n / 4);
  }
}

// reserve_room, then n elements (trivial ones left unwritten in a PagedVector).
template <class V>
void size_scratch(V& v, std::size_t n) {
  reserve_room(v, n);
  v.resize(n);
}

}  // namespace depostress
