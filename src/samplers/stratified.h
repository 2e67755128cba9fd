// Jittered (stratified) sampling. Every 1D request splits [0, 1) into spp
// strata and every 2D request splits the unit square into an nx x ny grid
// with nx * ny = spp exactly (nx the largest divisor of spp not above
// sqrt(spp), so 16 -> 4x4, 12 -> 3x4, a prime p -> 1 x p strips). Sample
// `index` of a pixel falls in stratum permute(index), a pseudo-random
// permutation of [0, spp) keyed by (pixel, dimension, seed) in the style of
// Kensler 2013 ("Correlated Multi-Jittered Sampling", hash-based permutations
// by cycle walking), and is jittered uniformly inside it. Over the spp samples
// of a pixel each stratum receives exactly one point; the strata order of
// different dimensions is decorrelated by the per-dimension key. An index >=
// spp (not used by the renderer) falls back to independent values.
//
// With R replicates, sample n of a pixel is sample n / R of replicate n % R
// (sampler.h), and each replicate is a jittered set of its own: replicate r
// has as many strata as it gets samples under the spp cap,
// replicate_samples(spp, r, R) (ceil or floor of spp / R), its own strata
// permutations and its own jitters, so the strata are full in every
// replicate once the pixel has its spp samples.
#pragma once

#include <radiant/sampler.h>

namespace radiant {

// A bijection of [0, n) chosen by `key`: i -> permute_index(i, n, key).
// Built from invertible operations on ceil(log2 n)-bit words and cycle
// walking (values >= n are mapped again until they land in [0, n)).
uint32_t permute_index(uint32_t i, uint32_t n, uint64_t key);

// The grid a 2D request uses for n samples: nx * ny == n, nx <= ny.
void stratified_grid(int n, int* nx, int* ny);

class StratifiedSampler final : public Sampler {
 public:
  StratifiedSampler(int spp, uint64_t seed, int replicates = 1);

  void start_pixel_sample(Pixel pixel, uint32_t index, uint32_t dimension) override;
  float get_1d() override;
  Vec2 get_2d() override;
  void skip(uint32_t dimensions) override { m_dimension += dimensions; }
  std::unique_ptr<Sampler> clone() const override { return std::make_unique<StratifiedSampler>(*this); }
  void first_2d(std::span<const PixelSampleId> samples, std::span<Vec2> out) override {
    first_2d_of(*this, samples, out);
  }

 private:
  // Keys of the current request: the strata permutation (per pixel and
  // dimension) and the jitter (per pixel, sample and dimension).
  uint64_t permutation_key() const;
  const auto& strata() const { return m_in_more ? m_more : m_fewer; }
  float jitter(uint32_t salt) const;

  // The strata of a replicate with n samples under the cap.
  struct Strata {
    uint32_t n = 1;
    int nx = 1, ny = 1;
  };

  int m_spp;
  uint32_t m_replicates;
  Strata m_more, m_fewer;  // replicates r < spp % R have one sample more
  bool m_in_more = true;   // whether the current replicate has m_more's strata
  uint64_t m_seed;
  uint64_t m_pixel_key = 0;    // hash of (pixel, seed)
  uint64_t m_request_base = 0;  // the current replicate's key
  bool m_has_key = false;
  Pixel m_pixel{0, 0};
  uint32_t m_sample = 0;  // the sample's number in its pixel (keys the jitter)
  uint32_t m_index = 0;   // its number within its replicate (picks the stratum)
  uint32_t m_dimension = 0;
};

}  // namespace radiant
