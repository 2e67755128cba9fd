#include "samplers/sobol.h"

#include <radiant/hash.h>

namespace radiant {

namespace {

constexpr uint32_t reverse_bits_portable(uint32_t x) {
  x = ((x >> 1) & 0x55555555u) | ((x & 0x55555555u) << 1);
  x = ((x >> 2) & 0x33333333u) | ((x & 0x33333333u) << 2);
  x = ((x >> 4) & 0x0f0f0f0fu) | ((x & 0x0f0f0f0fu) << 4);
  x = ((x >> 8) & 0x00ff00ffu) | ((x & 0x00ff00ffu) << 8);
  return (x >> 16) | (x << 16);
}

// The hash steps of Owen scrambling, applied to bit-reversed values: each
// step lets a bit depend only on the bits beneath it (addition,
// multiplication, xor with a multiple by an even number), so reversed back a
// bit depends only on the bits above it (Burley 2020, after Laine and
// Karras 2011).
uint32_t scramble_reversed(uint32_t x, uint32_t seed) {
  x += seed;
  x ^= x * 0x6c50b47cu;
  x ^= x * 0xb82f1e52u;
  x ^= x * 0xc7afe638u;
  x ^= x * 0x8d22f6e6u;
  return x;
}

// The second Sobol dimension is linear over GF(2) in the bits of the index:
// the xor of the direction numbers v_k of the set bits k (primitive
// polynomial x + 1: v_0 = 1/2, v_k = v_(k-1) xor v_(k-1) / 2). These tables
// hold that xor, bit-reversed, for each byte of the index.
struct Dimension1Tables {
  uint32_t byte[4][256];
};

constexpr Dimension1Tables make_dimension1_tables() {
  Dimension1Tables t{};
  uint32_t v[32] = {};
  v[0] = 0x80000000u;
  for (int k = 1; k < 32; ++k) v[k] = v[k - 1] ^ (v[k - 1] >> 1);
  for (int b = 0; b < 4; ++b)
    for (uint32_t j = 0; j < 256; ++j) {
      uint32_t x = 0;
      for (int k = 0; k < 8; ++k)
        if (j & (1u << k)) x ^= v[8 * b + k];
      t.byte[b][j] = reverse_bits_portable(x);
    }
  return t;
}

constexpr Dimension1Tables kDimension1 = make_dimension1_tables();

// reverse_bits(sobol_dimension1(i)).
uint32_t sobol_dimension1_reversed(uint32_t i) {
  return kDimension1.byte[0][i & 0xffu] ^ kDimension1.byte[1][(i >> 8) & 0xffu] ^
         kDimension1.byte[2][(i >> 16) & 0xffu] ^ kDimension1.byte[3][i >> 24];
}

}  // namespace

uint32_t reverse_bits(uint32_t x) {
  // Bytes swapped in one instruction, then the bits within each byte.
  x = __builtin_bswap32(x);
  x = ((x >> 1) & 0x55555555u) | ((x & 0x55555555u) << 1);
  x = ((x >> 2) & 0x33333333u) | ((x & 0x33333333u) << 2);
  return ((x >> 4) & 0x0f0f0f0fu) | ((x & 0x0f0f0f0fu) << 4);
}

uint32_t owen_scramble(uint32_t x, uint32_t seed) { return reverse_bits(scramble_reversed(reverse_bits(x), seed)); }

uint32_t sobol_dimension0(uint32_t i) { return reverse_bits(i); }

uint32_t sobol_dimension1(uint32_t i) { return reverse_bits(sobol_dimension1_reversed(i)); }

uint32_t shuffle_index(uint32_t index, uint32_t seed) {
  // Burley's nested uniform scramble of the index: output bit b depends on
  // input bits b and above, so [0, 2^k) maps to a constant high part and a
  // permutation of the low k bits.
  return owen_scramble(index, seed);
}

uint64_t SobolSampler::pixel_key(Pixel pixel) const {
  // hash_values(x, y, seed, 0x50b0) with its (seed, 0x50b0) part computed once.
  const uint64_t y_key = hash_combine(hash_values(static_cast<uint32_t>(pixel.y)), m_seed_key);
  return hash_combine(hash_values(static_cast<uint32_t>(pixel.x)), y_key);
}

void SobolSampler::start_pixel_sample(Pixel pixel, uint32_t index, uint32_t dimension) {
  m_dimension = dimension;
  CachedSample& c = m_cache[(static_cast<uint32_t>(pixel.y) % kCacheSide) * kCacheSide +
                            static_cast<uint32_t>(pixel.x) % kCacheSide];
  if (!c.valid || c.pixel != pixel) {
    c.pixel = pixel;
    c.pixel_key = pixel_key(pixel);
    c.valid = true;
    c.sample = index + 1;  // not yet a sample of this pixel
  }
  if (c.sample != index) {
    // replicate_index(index, m_replicates), with a shift for 2^k replicates.
    const ReplicateIndex ri = m_replicate_shift >= 0
                                  ? ReplicateIndex{index & (m_replicates - 1), index >> m_replicate_shift}
                                  : replicate_index(index, m_replicates);
    c.sample = index;
    c.index = ri.index;
    c.request_base = replicate_key(c.pixel_key, ri.replicate);
  }
  m_request_base = c.request_base;
  m_index_reversed = reverse_bits(c.index);
}

uint64_t SobolSampler::request_key() const {
  // One mix of the per-(pixel, replicate, seed) key with the dimension.
  return mix_bits(m_request_base ^ (0xd1b54a32d192ed03ULL * (uint64_t(m_dimension) + 1)));
}

// The requests below compute owen_scramble(sobol_dimension(shuffle_index(
// index, k0)), k1) with the bit reversals that cancel left out: the
// shuffled index, reversed, is sobol_dimension0 of it.
float SobolSampler::get_1d() {
  const uint64_t key = request_key();
  const uint32_t index = reverse_bits(scramble_reversed(m_index_reversed, static_cast<uint32_t>(key)));
  const uint32_t x = reverse_bits(scramble_reversed(index, static_cast<uint32_t>(key >> 32)));
  m_dimension += 1;
  return bits_to_unit_float(x);
}

Vec2 SobolSampler::get_2d() {
  const uint64_t key = request_key();
  const uint64_t key2 = mix_bits(key);
  const uint32_t index = reverse_bits(scramble_reversed(m_index_reversed, static_cast<uint32_t>(key)));
  const uint32_t x = reverse_bits(scramble_reversed(index, static_cast<uint32_t>(key >> 32)));
  const uint32_t y = reverse_bits(scramble_reversed(sobol_dimension1_reversed(index), static_cast<uint32_t>(key2)));
  m_dimension += 2;
  return {bits_to_unit_float(x), bits_to_unit_float(y)};
}

}  // namespace radiant
