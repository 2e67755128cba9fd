#include "samplers/sobol.h"

#include <radiant/hash.h>

namespace radiant {

uint32_t reverse_bits(uint32_t x) {
  x = ((x >> 1) & 0x55555555u) | ((x & 0x55555555u) << 1);
  x = ((x >> 2) & 0x33333333u) | ((x & 0x33333333u) << 2);
  x = ((x >> 4) & 0x0f0f0f0fu) | ((x & 0x0f0f0f0fu) << 4);
  x = ((x >> 8) & 0x00ff00ffu) | ((x & 0x00ff00ffu) << 8);
  return (x >> 16) | (x << 16);
}

uint32_t owen_scramble(uint32_t x, uint32_t seed) {
  // On the reversed bits, every step below only lets a bit depend on the
  // bits beneath it (addition, multiplication, xor with a multiple by an
  // even number): reversed back, a bit depends only on the bits above it,
  // which is Owen's nested scrambling with hashed flips (Burley 2020).
  x = reverse_bits(x);
  x += seed;
  x ^= x * 0x6c50b47cu;
  x ^= x * 0xb82f1e52u;
  x ^= x * 0xc7afe638u;
  x ^= x * 0x8d22f6e6u;
  return reverse_bits(x);
}

uint32_t sobol_dimension0(uint32_t i) { return reverse_bits(i); }

uint32_t sobol_dimension1(uint32_t i) {
  // Direction numbers of the second Sobol dimension (primitive polynomial
  // x + 1): v_0 = 1/2, v_k = v_(k-1) xor v_(k-1) / 2, i.e. the rows of
  // Pascal's triangle mod 2.
  uint32_t result = 0;
  for (uint32_t v = 0x80000000u; i != 0; i >>= 1, v ^= v >> 1) {
    if (i & 1u) result ^= v;
  }
  return result;
}

uint32_t shuffle_index(uint32_t index, uint32_t seed) {
  // Burley's nested uniform scramble of the index: output bit b depends on
  // input bits b and above, so [0, 2^k) maps to a constant high part and a
  // permutation of the low k bits.
  return owen_scramble(index, seed);
}

void SobolSampler::start_pixel_sample(Pixel pixel, uint32_t index, uint32_t dimension) {
  if (pixel != m_pixel || !m_has_key) {
    m_pixel_key = hash_values(static_cast<uint32_t>(pixel.x), static_cast<uint32_t>(pixel.y), m_seed, 0x50b0u);
    m_has_key = true;
  }
  m_pixel = pixel;
  m_index = index;
  m_dimension = dimension;
}

uint64_t SobolSampler::request_key() const {
  // One mix of the per-(pixel, seed) key with the dimension.
  return mix_bits(m_pixel_key ^ (0xd1b54a32d192ed03ULL * (uint64_t(m_dimension) + 1)));
}

float SobolSampler::get_1d() {
  const uint64_t key = request_key();
  const uint32_t index = shuffle_index(m_index, static_cast<uint32_t>(key));
  const uint32_t x = owen_scramble(sobol_dimension0(index), static_cast<uint32_t>(key >> 32));
  m_dimension += 1;
  return bits_to_unit_float(x);
}

Vec2 SobolSampler::get_2d() {
  const uint64_t key = request_key();
  const uint64_t key2 = mix_bits(key);
  const uint32_t index = shuffle_index(m_index, static_cast<uint32_t>(key));
  const uint32_t x = owen_scramble(sobol_dimension0(index), static_cast<uint32_t>(key >> 32));
  const uint32_t y = owen_scramble(sobol_dimension1(index), static_cast<uint32_t>(key2));
  m_dimension += 2;
  return {bits_to_unit_float(x), bits_to_unit_float(y)};
}

}  // namespace radiant
