#include <radiant/large_buffer.h>

#include <cstdint>
#include <cstring>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace radiant {

namespace {

constexpr size_t kHugePage = size_t(2) << 20;

size_t round_up(size_t bytes, size_t to) { return (bytes + to - 1) / to * to; }

}  // namespace

#if defined(__linux__)

void* allocate_large(size_t bytes) {
  if (bytes < kLargeBlockBytes) return ::operator new(bytes, std::align_val_t(kLargeBufferAlignment));
  const size_t size = round_up(bytes, kHugePage);
  // Map a huge page more than needed, then give back the unaligned head and
  // the tail, so that the block starts on a 2 MiB boundary.
  const size_t mapped = size + kHugePage;
  void* raw = mmap(nullptr, mapped, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (raw == MAP_FAILED) throw std::bad_alloc();
  const uintptr_t start = reinterpret_cast<uintptr_t>(raw);
  const uintptr_t aligned = round_up(start, kHugePage);
  if (aligned > start) munmap(raw, aligned - start);
  const uintptr_t end = start + mapped, used_end = aligned + size;
  if (end > used_end) munmap(reinterpret_cast<void*>(used_end), end - used_end);
  void* block = reinterpret_cast<void*>(aligned);
#if defined(MADV_HUGEPAGE)
  madvise(block, size, MADV_HUGEPAGE);  // a hint: without THP the pages stay 4 KiB
#endif
  return block;
}

void free_large(void* p, size_t bytes) noexcept {
  if (!p) return;
  if (bytes < kLargeBlockBytes) {
    ::operator delete(p, std::align_val_t(kLargeBufferAlignment));
    return;
  }
  munmap(p, round_up(bytes, kHugePage));
}

void* allocate_large_zeroed(size_t bytes) {
  void* p = allocate_large(bytes);
  if (bytes < kLargeBlockBytes) std::memset(p, 0, bytes);  // a fresh mapping is zeroed already
  return p;
}

#else

void* allocate_large_zeroed(size_t bytes) { return std::memset(allocate_large(bytes), 0, bytes); }

void* allocate_large(size_t bytes) { return ::operator new(bytes, std::align_val_t(kLargeBufferAlignment)); }
void free_large(void* p, size_t) noexcept { ::operator delete(p, std::align_val_t(kLargeBufferAlignment)); }

#endif

}  // namespace radiant
