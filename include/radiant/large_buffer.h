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
#pragma once

#include <cstddef>
#include <new>

namespace radiant {

inline constexpr size_t kLargeBlockBytes = size_t(4) << 20;
inline constexpr size_t kLargeBufferAlignment = 64;

// Throws std::bad_alloc when the system refuses; free_large() takes the
// same byte count back.
void* allocate_large(size_t bytes);
void free_large(void* p, size_t bytes) noexcept;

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

}  // namespace radiant
