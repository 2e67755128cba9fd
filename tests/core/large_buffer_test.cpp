// Huge-page blocks for a Film's per-pixel state (radiant/large_buffer.h):
// aligned to 2 MiB, zeroed, writable, and a Film built on them starts empty;
// the zeroed allocator's vectors start zero without writing a byte.
#include <radiant/film.h>
#include <radiant/large_buffer.h>

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <new>
#include <utility>
#include <vector>

namespace radiant::test {
namespace {

TEST(LargeBuffer, BigBlocksStartOn2MiBBoundariesAndAreZeroed) {
  for (size_t bytes : {kLargeBlockBytes, kLargeBlockBytes + 1, size_t(3) * kLargeBlockBytes + 4096}) {
    auto* p = static_cast<unsigned char*>(allocate_large(bytes));
    ASSERT_NE(p, nullptr);
#if defined(__linux__)
    EXPECT_EQ(reinterpret_cast<uintptr_t>(p) % (size_t(2) << 20), 0u) << bytes;
#endif
    size_t nonzero = 0;
    for (size_t i = 0; i < bytes; i += 4093) nonzero += p[i] != 0;
    EXPECT_EQ(nonzero + (p[bytes - 1] != 0), 0u) << bytes;
    std::memset(p, 0xab, bytes);  // every byte is ours
    EXPECT_EQ(p[bytes - 1], 0xab);
    free_large(p, bytes);
  }
  void* small = allocate_large(64);
  ASSERT_NE(small, nullptr);
  free_large(small, 64);
}

// A Film's PixelState is one 64-byte cache line: every block, small ones
// included, starts on a line, and so does every pixel of a small film.
TEST(LargeBuffer, EveryBlockAndEveryPixelStartsOnACacheLine) {
  std::vector<std::pair<void*, size_t>> blocks;
  for (size_t bytes : {size_t(24), size_t(40), size_t(64), size_t(100), size_t(1000), kLargeBlockBytes})
    for (int k = 0; k < 4; ++k) blocks.emplace_back(allocate_large(bytes), bytes);
  for (const auto& block : blocks) {
    EXPECT_EQ(reinterpret_cast<uintptr_t>(block.first) % kLargeBufferAlignment, 0u) << block.second;
    free_large(block.first, block.second);
  }
  const Film film(3, 5, {}, 1);
  for (size_t i = 0; i < film.pixel_count(); ++i)
    EXPECT_EQ(reinterpret_cast<uintptr_t>(&film.pixel(i)) % 64, 0u) << i;
}

TEST(LargeBuffer, AFilmOnHugePagesStartsEmpty) {
  Film film(512, 512, {"albedo"}, 8);
  for (size_t i = 0; i < film.pixel_count(); i += 997) {
    const PixelState& p = film.pixel(i);
    EXPECT_EQ(p.radiance.n, 0u);
    EXPECT_EQ(p.radiance.mean, Vec3d(0.0));
    EXPECT_EQ(film.extras(i).albedo, Vec3d(0.0));
    EXPECT_EQ(film.replicate_sum(i, 7), Vec3d(0.0));
  }
  EXPECT_TRUE(film.add_sample(film.pixel_count() - 1, Rgb(1.0f)));
  EXPECT_EQ(film.total_samples(), 1u);
}

// ZeroedBufferAllocator leaves value-initialised elements as the block's
// zero bytes: that is right only if value-initialising each type over zero
// bytes leaves them zero (the Film's three arrays). Built in place over a
// zeroed buffer, as the allocator would have built it: a copy of a local
// would carry whatever its padding held (clang's sanitizer build left
// PixelState's padding nonzero).
template <class T>
bool value_initialised_is_zero_bytes() {
  alignas(T) unsigned char bytes[sizeof(T)] = {};
  ::new (static_cast<void*>(bytes)) T{};
  for (unsigned char b : bytes)
    if (b != 0) return false;
  return true;
}

TEST(LargeBuffer, TheFilmsTypesValueInitialiseToZeroBytes) {
  struct NotZero {  // the check's own power: a member that starts at 1
    uint32_t n = 1;
  };
  EXPECT_FALSE(value_initialised_is_zero_bytes<NotZero>());
  EXPECT_TRUE(value_initialised_is_zero_bytes<PixelState>());
  EXPECT_TRUE(value_initialised_is_zero_bytes<PixelExtras>());
  EXPECT_TRUE(value_initialised_is_zero_bytes<Vec3d>());
}

// Small blocks come from operator new, which hands out memory used before:
// a vector on the zeroed allocator still starts with every element zero.
TEST(LargeBuffer, ZeroedVectorsStartZeroEvenOnReusedMemory) {
  for (size_t count : {size_t(3), size_t(40), size_t(1000)}) {
    for (int round = 0; round < 4; ++round) {
      // Dirty blocks of the same size, freed: the next allocation may reuse one.
      for (int k = 0; k < 4; ++k) {
        void* dirty = allocate_large(count * sizeof(PixelState));
        std::memset(dirty, 0x5a, count * sizeof(PixelState));
        free_large(dirty, count * sizeof(PixelState));
      }
      const std::vector<PixelState, ZeroedBufferAllocator<PixelState>> v(count);
      size_t nonzero = 0;
      for (const PixelState& p : v)
        nonzero += p.radiance.n != 0 || p.pass_target != 0 || p.radiance.mean != Vec3d(0.0) || p.radiance.m2 != Vec3d(0.0);
      EXPECT_EQ(nonzero, 0u) << count;
    }
  }
  // Elements built from a value are that value.
  const std::vector<Vec3d, ZeroedBufferAllocator<Vec3d>> ones(5, Vec3d(1.0));
  for (const Vec3d& v : ones) EXPECT_EQ(v, Vec3d(1.0));
}

}  // namespace
}  // namespace radiant::test
