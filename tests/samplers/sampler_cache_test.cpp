// The samplers keep the keys of the last pixel and sample between calls of
// start_pixel_sample; what they return must be bit-identical to a fresh
// sampler's for every (pixel, index, dimension), whatever the order of the
// calls: pixels switched back and forth, one sample started again at another
// dimension, a sample index repeated in another pixel.
#include <radiant/hash.h>
#include <radiant/sampler.h>

#include "samplers/sobol.h"

#include <gtest/gtest.h>

#include <vector>

namespace radiant {
namespace {

struct Query {
  Pixel pixel;
  uint32_t index, dimension;
};

// Four coordinates from (pixel, index, dimension): a get_2d, a get_1d and a
// get_1d, bit patterns kept.
struct Values {
  float a, b, c, d;
  bool operator==(const Values& o) const = default;
};

Values draw(Sampler& s, const Query& q) {
  s.start_pixel_sample(q.pixel, q.index, q.dimension);
  const Vec2 p = s.get_2d();
  const float c = s.get_1d();
  return {p.x, p.y, c, s.get_1d()};
}

// A hostile order: pixels alternating and revisited, every sample started
// twice (at dimension 0, then resumed at a later one as the render loop
// does), the same index in neighbouring pixels, and jumps back.
std::vector<Query> queries() {
  std::vector<Query> q;
  const Pixel pixels[] = {Pixel(0, 0), Pixel(1, 0), Pixel(0, 0), Pixel(37, 5), Pixel(1, 0), Pixel(5, 37),
                          Pixel(37, 5), Pixel(-1, 3), Pixel(4095, 4095), Pixel(0, 0)};
  for (int round = 0; round < 3; ++round)
    for (const Pixel& p : pixels)
      for (uint32_t i = 0; i < 24; i += 1 + uint32_t(round)) {
        q.push_back({p, i, 0});
        q.push_back({p, i, 2 + uint32_t(round)});
        q.push_back({p, i, 2 + uint32_t(round)});  // the same start again
        q.push_back({p + Pixel(1, 0), i, 2});      // same index, next pixel
        q.push_back({p + Pixel(1, 1), i, 2});      // same index, next row
        q.push_back({p, i, 7});                    // back
      }
  // Indices in reverse and across a pixel's whole range of dimensions.
  for (uint32_t i = 24; i-- > 0;)
    for (uint32_t d = 0; d < 30; d += 3) q.push_back({Pixel(int(i) % 3, 2), i, d});
  return q;
}

TEST(SamplerKeyCache, ValuesAreBitIdenticalToAFreshSampler) {
  for (SamplerType type : {SamplerType::Independent, SamplerType::Stratified, SamplerType::Sobol})
    for (int replicates : {1, 3, 8})
      for (uint64_t seed : {0u, 9u}) {
        const int spp = 24;
        auto reused = make_sampler(type, spp, seed, replicates);
        auto clone_source = make_sampler(type, spp, seed, replicates);
        draw(*clone_source, {Pixel(3, 3), 5, 1});
        auto cloned = clone_source->clone();  // a clone carries the cached keys
        const auto qs = queries();
        for (size_t k = 0; k < qs.size(); ++k) {
          auto fresh = make_sampler(type, spp, seed, replicates);
          const Values expected = draw(*fresh, qs[k]);
          ASSERT_EQ(draw(*reused, qs[k]), expected) << to_string(type) << " R " << replicates << " query " << k;
          ASSERT_EQ(draw(*cloned, qs[k]), expected) << to_string(type) << " R " << replicates << " query " << k;
        }
      }
}

// The independent sampler evaluates hash_values(x, y, index, seed) in parts;
// its values are still those of the whole hash (the formula of the sampler
// before the cache: coordinate d of a sample is the top 24 bits of
// mix_bits(key ^ 0x632be59bd9b4e019 * (d + 1))).
TEST(SamplerKeyCache, IndependentValuesAreThoseOfTheWholeHash) {
  const uint64_t seed = 12345;
  auto s = make_sampler(SamplerType::Independent, 16, seed);
  for (const Query& q : queries()) {
    const uint64_t key =
        hash_values(static_cast<uint32_t>(q.pixel.x), static_cast<uint32_t>(q.pixel.y), q.index, seed);
    s->start_pixel_sample(q.pixel, q.index, q.dimension);
    for (uint64_t d = q.dimension; d < q.dimension + 3; ++d) {
      const uint32_t bits = static_cast<uint32_t>(mix_bits(key ^ (0x632be59bd9b4e019ULL * (d + 1))));
      ASSERT_EQ(s->get_1d(), bits_to_unit_float(bits)) << q.pixel.x << "," << q.pixel.y << " " << q.index;
    }
  }
}

// The Sobol sampler keeps the keys per pixel of a tile and hashes the pixel
// key's (seed, tag) part once; its values are still those of the formula
// written out from the public pieces (sobol.h): the pixel key
// hash_values(x, y, seed, 0x50b0), the replicate's key, one mix per request
// with the dimension, a second mix for a 2D request's y.
TEST(SamplerKeyCache, SobolValuesAreThoseOfTheWholeHash) {
  for (int replicates : {1, 3, 8})
    for (uint64_t seed : {0u, 77u}) {
      auto s = make_sampler(SamplerType::Sobol, 24, seed, replicates);
      for (const Query& q : queries()) {
        const uint64_t pixel_key =
            hash_values(static_cast<uint32_t>(q.pixel.x), static_cast<uint32_t>(q.pixel.y), seed, 0x50b0u);
        const ReplicateIndex ri = replicate_index(q.index, uint32_t(replicates));
        const uint64_t base = replicate_key(pixel_key, ri.replicate);
        s->start_pixel_sample(q.pixel, q.index, q.dimension);
        for (uint64_t d = q.dimension; d < q.dimension + 6; d += 2) {
          const uint64_t key = mix_bits(base ^ (0xd1b54a32d192ed03ULL * (d + 1)));
          const uint64_t key2 = mix_bits(key);
          const uint32_t index = shuffle_index(ri.index, static_cast<uint32_t>(key));
          const float x = bits_to_unit_float(owen_scramble(sobol_dimension0(index), static_cast<uint32_t>(key >> 32)));
          const float y = bits_to_unit_float(owen_scramble(sobol_dimension1(index), static_cast<uint32_t>(key2)));
          const Vec2 u = s->get_2d();
          ASSERT_EQ(u.x, x) << q.pixel.x << "," << q.pixel.y << " " << q.index << " d " << d;
          ASSERT_EQ(u.y, y) << q.pixel.x << "," << q.pixel.y << " " << q.index << " d " << d;
        }
      }
    }
}

}  // namespace
}  // namespace radiant
