// Independent uniform samples from a counter-based hash (no state beyond the
// counter): the baseline every other sampler is measured against.
#pragma once

#include <radiant/hash.h>
#include <radiant/sampler.h>

namespace radiant {

class IndependentSampler final : public Sampler {
 public:
  explicit IndependentSampler(uint64_t seed) : m_seed_hash(hash_values(seed)) {}

  // The key is hash_values(pixel.x, pixel.y, index, seed) (hash.h), evaluated
  // from the inside out with the terms kept from the previous call: the
  // seed's always, the index's while it stays (a full pass draws the same
  // index in every pixel), the row's while y and the index stay, so a new
  // pixel of the same row costs two mixes, and the same (pixel, index) again
  // none (the render loop starts every sample twice).
  void start_pixel_sample(Pixel pixel, uint32_t index, uint32_t dimension) override {
    m_dimension = dimension;
    if (m_has_key && pixel == m_pixel && index == m_index) return;
    const bool new_index = !m_has_key || index != m_index;
    if (new_index) m_index_key = hash_combine(hash_values(index), m_seed_hash);
    if (new_index || pixel.y != m_pixel.y)
      m_row_key = hash_combine(hash_values(static_cast<uint32_t>(pixel.y)), m_index_key);
    if (!m_has_key || pixel.x != m_pixel.x) m_pixel_x_hash = hash_values(static_cast<uint32_t>(pixel.x));
    m_pixel = pixel;
    m_index = index;
    m_has_key = true;
    m_key = hash_combine(m_pixel_x_hash, m_row_key);
  }
  float get_1d() override { return bits_to_unit_float(static_cast<uint32_t>(next_bits())); }
  Vec2 get_2d() override {
    const float a = get_1d();
    return {a, get_1d()};
  }
  void skip(uint32_t dimensions) override { m_dimension += dimensions; }
  std::unique_ptr<Sampler> clone() const override { return std::make_unique<IndependentSampler>(*this); }
  void first_2d(std::span<const PixelSampleId> samples, std::span<Vec2> out) override {
    first_2d_of(*this, samples, out);
  }

 private:
  uint64_t next_bits() { return mix_bits(m_key ^ (0x632be59bd9b4e019ULL * ++m_dimension)); }

  uint64_t m_seed_hash;                             // hash_values(seed)
  uint64_t m_pixel_x_hash = 0;  // hash_values(pixel.x)
  uint64_t m_index_key = 0;     // hash_values(index, seed)
  uint64_t m_row_key = 0;       // hash_values(pixel.y, index, seed)
  bool m_has_key = false;
  Pixel m_pixel{0, 0};
  uint32_t m_index = 0;
  uint64_t m_key = 0;
  uint64_t m_dimension = 0;
};

}  // namespace radiant
