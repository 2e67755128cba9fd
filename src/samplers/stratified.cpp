#include "samplers/stratified.h"

#include <radiant/hash.h>

#include <cmath>

namespace radiant {

uint32_t permute_index(uint32_t i, uint32_t n, uint64_t key) {
  if (n <= 1) return 0;
  // The smallest all-ones mask covering n - 1.
  uint32_t mask = n - 1;
  mask |= mask >> 1;
  mask |= mask >> 2;
  mask |= mask >> 4;
  mask |= mask >> 8;
  mask |= mask >> 16;
  const uint32_t k0 = static_cast<uint32_t>(key) & mask, k1 = static_cast<uint32_t>(key >> 32) & mask;
  const uint32_t k2 = static_cast<uint32_t>(key >> 17) & mask;
  // Rounds of invertible steps on words of the mask's width (xor with a key,
  // multiplication by an odd number and addition modulo 2^bits, xor with a
  // right shift of itself). Cycle walking: the orbit of i under this
  // bijection of [0, mask] re-enters [0, n) after fewer than two steps on
  // average (n > mask / 2), and restricted to [0, n) it is a bijection.
  do {
    i ^= k0;
    i = (i * 0xe170893du) & mask;
    i ^= i >> 4;
    i ^= k1;
    i ^= i >> 1;
    i = (i * 0x0929eb3fu) & mask;
    i = (i + k2) & mask;
    i ^= i >> 3;
    i = (i * 0x6935fa69u) & mask;
    i ^= i >> 11;
    i = (i * 0x74dcb303u) & mask;
    i ^= i >> 2;
    i ^= k2 >> 1;
    i = (i * 0x9e485565u) & mask;
    i ^= i >> 5;
  } while (i >= n);
  return i;
}

void stratified_grid(int n, int* nx, int* ny) {
  int best = 1;
  for (int d = 1; d * d <= n; ++d)
    if (n % d == 0) best = d;
  *nx = best;
  *ny = n / best;
}

StratifiedSampler::StratifiedSampler(int spp, uint64_t seed, int replicates)
    : m_spp(std::max(spp, 1)), m_replicates(static_cast<uint32_t>(std::max(1, replicates))), m_seed(seed) {
  const uint32_t cap = static_cast<uint32_t>(m_spp);
  m_more.n = std::max(1u, replicate_samples(cap, 0, m_replicates));
  m_fewer.n = std::max(1u, replicate_samples(cap, m_replicates - 1, m_replicates));
  stratified_grid(int(m_more.n), &m_more.nx, &m_more.ny);
  stratified_grid(int(m_fewer.n), &m_fewer.nx, &m_fewer.ny);
}

void StratifiedSampler::start_pixel_sample(Pixel pixel, uint32_t index, uint32_t dimension) {
  m_dimension = dimension;
  // The same sample again: its keys are those of the previous call.
  if (m_has_key && pixel == m_pixel && index == m_sample) return;
  if (pixel != m_pixel || !m_has_key) {
    m_pixel_key = hash_values(static_cast<uint32_t>(pixel.x), static_cast<uint32_t>(pixel.y), m_seed, 0x5a17u);
    m_has_key = true;
  }
  m_pixel = pixel;
  const ReplicateIndex ri = replicate_index(index, m_replicates);
  m_request_base = replicate_key(m_pixel_key, ri.replicate);
  m_in_more = replicate_samples(static_cast<uint32_t>(m_spp), ri.replicate, m_replicates) == m_more.n;
  m_sample = index;
  m_index = ri.index;
}

uint64_t StratifiedSampler::permutation_key() const {
  return mix_bits(m_request_base ^ (0xd1b54a32d192ed03ULL * (uint64_t(m_dimension) + 1)));
}

float StratifiedSampler::jitter(uint32_t salt) const {
  const uint64_t d = uint64_t(m_dimension + salt) + 1;
  const uint64_t h = mix_bits(m_pixel_key + mix_bits((uint64_t(m_sample) << 32 | d) * 0x9e3779b97f4a7c15ULL));
  return bits_to_unit_float(static_cast<uint32_t>(h >> 16));
}

float StratifiedSampler::get_1d() {
  float v;
  const uint32_t n = strata().n;
  if (m_index >= n) {
    v = jitter(0);
  } else {
    const uint32_t s = permute_index(m_index, n, permutation_key());
    v = std::min((float(s) + jitter(0)) / float(n), kOneMinusEpsilon);
  }
  m_dimension += 1;
  return v;
}

Vec2 StratifiedSampler::get_2d() {
  Vec2 v;
  const auto& st = strata();
  if (m_index >= st.n) {
    v = {jitter(0), jitter(1)};
  } else {
    const uint32_t s = permute_index(m_index, st.n, permutation_key());
    const uint32_t sx = s % st.nx, sy = s / st.nx;
    v = {std::min((float(sx) + jitter(0)) / float(st.nx), kOneMinusEpsilon),
         std::min((float(sy) + jitter(1)) / float(st.ny), kOneMinusEpsilon)};
  }
  m_dimension += 2;
  return v;
}

}  // namespace radiant
