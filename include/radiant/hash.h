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
template <typename... Rest>
inline uint64_t hash_values(uint64_t a, Rest... rest) {
  return mix_bits(hash_values(a) ^ (hash_values(static_cast<uint64_t>(rest)...) * 0xbf58476d1ce4e5b9ULL));
}

// The top 24 bits of a 32-bit value as a float in [0, 1).
inline float bits_to_unit_float(uint32_t bits) { return static_cast<float>(bits >> 8) * 0x1p-24f; }

}  // namespace radiant
