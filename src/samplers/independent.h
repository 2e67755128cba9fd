// Independent uniform samples from a counter-based hash (no state beyond the
// counter): the baseline every other sampler is measured against.
#pragma once

#include <radiant/hash.h>
#include <radiant/sampler.h>

namespace radiant {

class IndependentSampler final : public Sampler {
 public:
  IndependentSampler(int spp, uint64_t seed) : m_spp(spp), m_seed(seed) {}

  void start_pixel_sample(Pixel pixel, uint32_t index, uint32_t dimension) override {
    m_key = hash_values(static_cast<uint32_t>(pixel.x), static_cast<uint32_t>(pixel.y), index, m_seed);
    m_dimension = dimension;
  }
  float get_1d() override { return bits_to_unit_float(static_cast<uint32_t>(next_bits())); }
  Vec2 get_2d() override {
    const float a = get_1d();
    return {a, get_1d()};
  }
  int samples_per_pixel() const override { return m_spp; }
  std::unique_ptr<Sampler> clone() const override { return std::make_unique<IndependentSampler>(*this); }

 private:
  uint64_t next_bits() { return mix_bits(m_key ^ (0x632be59bd9b4e019ULL * ++m_dimension)); }

  int m_spp;
  uint64_t m_seed;
  uint64_t m_key = 0;
  uint64_t m_dimension = 0;
};

}  // namespace radiant
