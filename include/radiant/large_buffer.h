// Storage for arrays of many megabytes that are filled once and live for a
// whole render (a Film's pixel state: 136 bytes a pixel, 34 MiB at 512x512,
// 84 MiB with 8 replicates).
//
// Fresh memory costs a page fault per 4 KiB page the first time it is
// touched. In a virtual machine a fault is expensive: on the machine of
// docs/performance.md, constructing a 512x512 film of 8 replicates took
// 0.17-0.28 CPU seconds, almost all of it in the kernel's fault path: a third
// of what an 8-spp render of the 250k-triangle box then takes.
// Blocks of at least kLargeBlockBytes are therefore mapped on their own,
// aligned to 2 MiB and marked for transparent huge pages (Linux
// madvise(MADV_HUGEPAGE), which the default THP setting "madvise" honours):
// one fault per 2 MiB. The kernel hands the pages over zeroed. Where huge
// pages are unavailable the block is an ordinary mapping; smaller blocks and
// other systems use operator new. Every block starts on a 64-byte cache line
// at least (kLargeBufferAlignment: a Film's PixelState is one line). Nothing
// about the values stored changes.
//
// ZeroedBufferAllocator goes one step further for arrays sized once, when
// they are built: its blocks come zeroed (the kernel's fresh pages, or a
// memset for small blocks), and it leaves value-initialised elements as those
// zero bytes, so that building a vector of n elements writes nothing. A page
// is then first touched by whatever uses it: a Film's pixel state by the
// first pass, its AOV sums only by a render that has AOVs. Only for types
// whose value-initialised object is all zero bytes (trivially copyable, no
// pointer members; a test checks each type used) and only for vectors that
// never grow or shrink in place.
#pragma once

#include <cstddef>
#include <new>
#include <type_traits>
#include <utility>

namespace radiant {

inline constexpr size_t kLargeBlockBytes = size_t(4) << 20;
inline constexpr size_t kLargeBufferAlignment = 64;

// Throws std::bad_alloc when the system refuses; free_large() takes the
// same byte count back.
void* allocate_large(size_t bytes);
void free_large(void* p, size_t bytes) noexcept;
// As allocate_large, every byte 0 (free it with free_large).
void* allocate_large_zeroed(size_t bytes);

// A std::allocator stand-in over allocate_large (for std::vector).
template <class T>
struct LargeBufferAllocator {
  using value_type = T;
  LargeBufferAllocator() = default;
  template <class U>
  LargeBufferAllocator(const LargeBufferAllocator<U>&) noexcept {}
  static_assert(alignof(T) <= kLargeBufferAlignment);
  T* allocate(size_t n) {
    if (n > size_t(-1) / sizeof(T)) throw std::bad_alloc();
    return static_cast<T*>(allocate_large(n * sizeof(T)));
  }
  void deallocate(T* p, size_t n) noexcept { free_large(p, n * sizeof(T)); }
  template <class U>
  bool operator==(const LargeBufferAllocator<U>&) const noexcept {
    return true;
  }
};

// LargeBufferAllocator whose blocks start zeroed and whose value
// initialisation (construct(p) with no argument) writes nothing (see above).
template <class T>
struct ZeroedBufferAllocator {
  using value_type = T;
  ZeroedBufferAllocator() = default;
  template <class U>
  ZeroedBufferAllocator(const ZeroedBufferAllocator<U>&) noexcept {}
  static_assert(alignof(T) <= kLargeBufferAlignment);
  static_assert(std::is_trivially_copyable_v<T> && std::is_trivially_destructible_v<T>);
  T* allocate(size_t n) {
    if (n > size_t(-1) / sizeof(T)) throw std::bad_alloc();
    return static_cast<T*>(allocate_large_zeroed(n * sizeof(T)));
  }
  void deallocate(T* p, size_t n) noexcept { free_large(p, n * sizeof(T)); }
  // The block's zero bytes are the value-initialised element.
  template <class U>
  void construct(U*) noexcept {}
  template <class U, class A, class... Rest>
  void construct(U* p, A&& a, Rest&&... rest) {
    ::new (static_cast<void*>(p)) U(std::forward<A>(a), std::forward<Rest>(rest)...);
  }
  template <class U>
  bool operator==(const ZeroedBufferAllocator<U>&) const noexcept {
    return true;
  }
};

}  // namespace radiant
