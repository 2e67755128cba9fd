// Integer hashing for counter-based random numbers: every random value in
// radiant is a pure function of (pixel, sample index, dimension, seed).
#pragma once

#include <cstdint>

namespace radiant {

// 64-bit finaliser with good avalanche (the "splitmix64" mixing constants).
inline uint64_t mix_bits(uint64_t v) {
  v ^= v >> 31;
  v *= 0x7fb5d329728ea185ULL;
  v ^= v >> 27;
  v *= 0x81dadef4bc2dd44dULL;
  v ^= v >> 33;
  return v;
}

inline uint64_t hash_values(uint64_t a) { return mix_bits(a + 0x9e3779b97f4a7c15ULL); }
// hash_values(a, rest...) from hash_values(a) and hash_values(rest...): a
// sampler keeps the hashes of the parts that change less often (the seed,
// the pixel) and combines only the rest.
inline uint64_t hash_combine(uint64_t head, uint64_t rest) { return mix_bits(head ^ (rest * 0xbf58476d1ce4e5b9ULL)); }
template <typename... Rest>
inline uint64_t hash_values(uint64_t a, Rest... rest) {
  return hash_combine(hash_values(a), hash_values(static_cast<uint64_t>(rest)...));
}

// The top 24 bits of a 32-bit value as a float in [0, 1).
inline float bits_to_unit_float(uint32_t bits) { return static_cast<float>(bits >> 8) * 0x1p-24f; }

}  // namespace radiant
