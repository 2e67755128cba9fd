// Sobol points with hash-based Owen scrambling (Burley 2020, "Practical
// Hash-based Owen Scrambling", JCGT 9(4)). Every 2D request takes the first
// two Sobol dimensions, which together form a (0,2)-sequence in base 2, and
// every 1D request the first (van der Corput). For the request at dimension d
// of a pixel, a key hashed from (pixel, d, seed)
//   1. shuffles the sample index by a nested uniform (Owen) scramble of its
//      bits, so that every (pixel, dimension) sees its own order of the
//      sequence while the first 2^k indices still map to a full
//      (0,k,2)-net (the generator matrices are upper triangular: only the
//      low k bits of the index reach the top k bits of the point, and the
//      shuffle permutes those low bits);
//   2. Owen-scrambles each coordinate with its own hashed seed, which keeps
//      the net property and makes the points uniformly distributed.
// The first 2^k samples of a pixel therefore have exactly one point in every
// elementary interval of area 2^-k, for every request. Values are 24-bit
// floats, so the structure holds up to 2^24 samples per pixel.
//
// With R replicates, sample n of a pixel is sample n / R of replicate n % R
// (sampler.h), and every replicate hashes its own keys: R independent Owen
// scrambles, each replicate's first 2^k samples a (0,k,2)-net of its own.
#pragma once

#include <radiant/sampler.h>

#include <algorithm>
#include <array>
#include <bit>

namespace radiant {

// Reverses the 32 bits of x.
uint32_t reverse_bits(uint32_t x);
// Owen scrambling of the binary fraction x / 2^32 by a hash (Burley 2020,
// after Laine and Karras 2011): output bit k (from the top) depends only on
// the input bits above it and on the seed.
uint32_t owen_scramble(uint32_t x, uint32_t seed);
// The first two Sobol dimensions of index i as 32-bit binary fractions.
uint32_t sobol_dimension0(uint32_t i);
uint32_t sobol_dimension1(uint32_t i);

// The per-request index shuffle: maps [0, 2^k) onto indices whose low k bits
// are a permutation of [0, 2^k) and whose higher bits are constant, for
// every k (so prefixes of 2^k samples stay (0,k,2)-nets).
uint32_t shuffle_index(uint32_t index, uint32_t seed);

class SobolSampler final : public Sampler {
 public:
  explicit SobolSampler(uint64_t seed, int replicates = 1)
      : m_replicates(static_cast<uint32_t>(std::max(1, replicates))),
        m_replicate_shift(std::has_single_bit(m_replicates) ? std::countr_zero(m_replicates) : -1),
        m_seed(seed),
        m_seed_key(hash_values(seed, 0x50b0u)) {}

  void start_pixel_sample(Pixel pixel, uint32_t index, uint32_t dimension) override;
  float get_1d() override;
  Vec2 get_2d() override;
  void skip(uint32_t dimensions) override { m_dimension += dimensions; }
  std::unique_ptr<Sampler> clone() const override { return std::make_unique<SobolSampler>(*this); }
  void first_2d(std::span<const PixelSampleId> samples, std::span<Vec2> out) override {
    first_2d_of(*this, samples, out);
  }

 private:
  uint64_t request_key() const;
  uint64_t pixel_key(Pixel pixel) const;

  // The keys of one sample: the tile renderer starts every sample of a
  // round twice (camera, then shading) with a round's other pixels in
  // between, so the keys are kept per pixel of a 16 x 16 tile (direct
  // mapped on the low 4 bits of x and y).
  struct CachedSample {
    Pixel pixel{0, 0};
    uint32_t sample = 0;          // the sample's number in its pixel
    uint32_t index = 0;           // within the replicate
    uint64_t pixel_key = 0;       // hash of (pixel, seed)
    uint64_t request_base = 0;    // the sample's replicate's key
    bool valid = false;
  };
  static constexpr size_t kCacheSide = 16;

  uint32_t m_replicates;
  int m_replicate_shift;  // log2 of m_replicates when a power of two (no division), else -1
  uint64_t m_seed;
  uint64_t m_seed_key;  // hash_values(seed, 0x50b0): the pixel key's constant part
  std::array<CachedSample, kCacheSide * kCacheSide> m_cache{};
  uint64_t m_request_base = 0;  // the current replicate's key
  uint32_t m_index_reversed = 0;  // reverse_bits of the index within the replicate
  uint32_t m_dimension = 0;
};

}  // namespace radiant
