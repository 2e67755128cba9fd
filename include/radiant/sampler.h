// Sample generators. A sampler hands out the coordinates of one sample of one
// pixel, dimension after dimension. Every value depends only on (pixel, sample
// index, dimension, seed), never on the thread or the order pixels are
// visited in, so a render is the same for any thread count.
#pragma once

#include <radiant/math.h>

#include <glm/vec2.hpp>

#include <memory>
#include <string>

namespace radiant {

using Pixel = glm::ivec2;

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
  virtual int samples_per_pixel() const = 0;
  // A fresh copy for another thread.
  virtual std::unique_ptr<Sampler> clone() const = 0;
};

enum class SamplerType { Independent, Stratified, Sobol };

// Creates the named sampler for spp samples per pixel.
std::unique_ptr<Sampler> make_sampler(SamplerType type, int spp, uint64_t seed);
// Parses "independent", "stratified" or "sobol"; throws InputError otherwise.
SamplerType parse_sampler_type(const std::string& name);
std::string to_string(SamplerType type);

}  // namespace radiant
