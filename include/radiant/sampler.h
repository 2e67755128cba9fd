// Sample generators. A sampler hands out the coordinates of one sample of one
// pixel, dimension after dimension. Every value depends only on (pixel, sample
// index, dimension, seed), never on the thread or the order pixels are
// visited in, so a render is the same for any thread count.
#pragma once

#include <radiant/hash.h>
#include <radiant/math.h>

#include <glm/vec2.hpp>

#include <memory>
#include <span>
#include <string>
#include <vector>

namespace radiant {

using Pixel = glm::ivec2;

// One sample of one pixel: the pixel and the sample's number in it.
struct PixelSampleId {
  Pixel pixel;
  uint32_t index;
};

class Sampler {
 public:
  virtual ~Sampler() = default;
  // Moves to sample `index` (0 <= index < spp) of `pixel`, at `dimension`
  // (the number of coordinates already consumed: get_1d takes one, get_2d
  // two), so that a sample can be resumed after the camera's dimensions.
  virtual void start_pixel_sample(Pixel pixel, uint32_t index, uint32_t dimension = 0) = 0;
  // The next coordinate in [0, 1).
  virtual float get_1d() = 0;
  // The next two coordinates, a 2D point (stratified together where the
  // sampler stratifies).
  virtual Vec2 get_2d() = 0;
  // Skips `dimensions` coordinates, as that many get_1d() calls would, so
  // that what follows keeps its dimensions whether or not they were drawn.
  virtual void skip(uint32_t dimensions) {
    for (uint32_t d = 0; d < dimensions; ++d) get_1d();
  }
  // A fresh copy for another thread.
  virtual std::unique_ptr<Sampler> clone() const = 0;
  // The first two coordinates (the camera's) of a batch of samples:
  // out[i] is start_pixel_sample(samples[i].pixel, samples[i].index) then
  // get_2d(), and the sampler is left where the last sample's get_2d() left
  // it. One virtual call for the tile renderer's round; the final samplers
  // override it with the same loop, their own calls then inlined.
  virtual void first_2d(std::span<const PixelSampleId> samples, std::span<Vec2> out) {
    first_2d_of(*this, samples, out);
  }

 protected:
  template <typename S>
  static void first_2d_of(S& sampler, std::span<const PixelSampleId> samples, std::span<Vec2> out) {
    for (size_t i = 0; i < samples.size(); ++i) {
      sampler.start_pixel_sample(samples[i].pixel, samples[i].index, 0);
      out[i] = sampler.get_2d();
    }
  }
};

enum class SamplerType { Independent, Stratified, Sobol };

// Replicates (randomised quasi-Monte Carlo, docs/estimators.md): the
// quasi-random samplers split a pixel's samples into R independently
// randomised replicates, interleaved: sample n of a pixel is sample n / R of
// replicate n % R. Each replicate is a quasi-random point set of its own
// (its own Owen scramble for sobol, its own strata permutation and jitter
// for stratified), so the replicate means are independent and their spread
// is the error of the pixel. R = 1 is one randomisation (the sampler as it
// was before replicates). The independent sampler has no replicates: its
// samples are independent already.
struct ReplicateIndex {
  uint32_t replicate;  // in [0, R)
  uint32_t index;      // the sample's number within its replicate
};
inline ReplicateIndex replicate_index(uint32_t n, uint32_t replicates) {
  return {n % replicates, n / replicates};
}
// How many of a pixel's first n samples fall in replicate r (of R).
inline uint32_t replicate_samples(uint32_t n, uint32_t r, uint32_t replicates) {
  return n > r ? (n - r - 1) / replicates + 1 : 0;
}
// The key of replicate r's randomisation from a pixel's key: replicate 0
// keeps the pixel's key (so R = 1 is the sampler without replicates), the
// others get independent hashes of it.
inline uint64_t replicate_key(uint64_t pixel_key, uint32_t r) {
  return r == 0 ? pixel_key : mix_bits(pixel_key ^ (0x9e3779b97f4a7c15ULL * r));
}
// The replicates a sampler of this type uses for the requested R: 1 for the
// independent sampler, R otherwise.
int effective_replicates(SamplerType type, int replicates);

// Creates the named sampler for spp samples per pixel, split into
// `replicates` replicates (ignored by the independent sampler).
std::unique_ptr<Sampler> make_sampler(SamplerType type, int spp, uint64_t seed, int replicates = 1);
// Parses "independent", "stratified" or "sobol"; throws InputError otherwise.
SamplerType parse_sampler_type(const std::string& name);
// The names parse_sampler_type accepts, in order (for --help).
std::vector<std::string> sampler_type_names();
std::string to_string(SamplerType type);

}  // namespace radiant
