// Sampler::first_2d, the tile renderer's one call for a round's camera
// coordinates, gives each sample what start_pixel_sample + get_2d give it,
// to the bit, and leaves the sampler where the last get_2d() left it.
#include <radiant/sampler.h>

#include <gtest/gtest.h>

#include <vector>

namespace radiant {
namespace {

TEST(SamplerFirst2d, SameAsOneSampleAtATime) {
  for (SamplerType type : {SamplerType::Independent, SamplerType::Stratified, SamplerType::Sobol}) {
    SCOPED_TRACE(to_string(type));
    const auto batch = make_sampler(type, 16, 3, 4);
    const auto single = make_sampler(type, 16, 3, 4);
    // A 4x3 tile, each pixel's samples in a row, a pixel repeated at the end.
    std::vector<PixelSampleId> samples;
    for (int y = 5; y < 8; ++y)
      for (int x = 9; x < 13; ++x)
        for (uint32_t n = 0; n < 3; ++n) samples.push_back({Pixel(x, y), 2 + n});
    samples.push_back({Pixel(9, 5), 7});
    std::vector<Vec2> out(samples.size());
    batch->first_2d(samples, out);
    for (size_t i = 0; i < samples.size(); ++i) {
      single->start_pixel_sample(samples[i].pixel, samples[i].index);
      const Vec2 u = single->get_2d();
      ASSERT_EQ(out[i].x, u.x) << i;
      ASSERT_EQ(out[i].y, u.y) << i;
    }
    // Both continue with the last sample's third coordinate.
    EXPECT_EQ(batch->get_1d(), single->get_1d());
  }
}

}  // namespace
}  // namespace radiant
