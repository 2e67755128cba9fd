// float_quotient_at_most (float_quotient.h) against the float division it
// replaces: the same answer for quotients a few units in the last place
// either side of the limit (where the midpoint rule decides), at the limit
// itself, for limits with an even and an odd last significand bit, and for
// random, huge, tiny, zero, infinite and NaN numerators.
#include "core/float_quotient.h"

#include <radiant/hash.h>
#include <radiant/spherical.h>

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <limits>

namespace radiant {
namespace {

void expect_as_division(float e, float w, float limit) {
  ASSERT_EQ(float_quotient_at_most(e, w, limit), e / w <= limit) << e << " / " << w << " against " << limit;
}

float unit(uint64_t key, uint32_t i) { return bits_to_unit_float(uint32_t(hash_values(key, i))); }

TEST(FloatQuotient, DecidesAsTheDivisionNearTheLimit) {
  const float spherical_limit = kFloatSampleTolerance * 0x1p24f;
  const float odd_limit = std::bit_cast<float>(std::bit_cast<uint32_t>(spherical_limit) | 1u);
  const float even_limit = std::bit_cast<float>(std::bit_cast<uint32_t>(spherical_limit) & ~1u);
  int at_or_below = 0, above = 0;
  for (float limit : {spherical_limit, odd_limit, even_limit, 1.0f, 3.0f}) {
    for (uint64_t key = 0; key < 20000; ++key) {
      const float w = std::exp2(-30.0f + 60.0f * unit(key, 0));
      // e near limit w: the exact product's neighbours, a few ulp each way.
      float e = limit * w;
      for (int k = 0; k < 6; ++k) e = std::nextafter(e, 0.0f);
      for (int k = 0; k < 12; ++k, e = std::nextafter(e, std::numeric_limits<float>::infinity())) {
        expect_as_division(e, w, limit);
        (e / w <= limit ? at_or_below : above) += 1;
      }
    }
  }
  // Both answers occur, so the neighbourhood of the limit is exercised.
  EXPECT_GT(at_or_below, 100000);
  EXPECT_GT(above, 100000);
}

TEST(FloatQuotient, DecidesAsTheDivisionEverywhere) {
  const float limit = kFloatSampleTolerance * 0x1p24f;
  const float specials[] = {0.0f, -0.0f, std::numeric_limits<float>::infinity(),
                            std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::denorm_min(),
                            std::numeric_limits<float>::max()};
  for (float e : specials)
    for (float w : {std::numeric_limits<float>::denorm_min(), 1e-30f, 1.0f, 3e38f}) expect_as_division(e, w, limit);
  for (uint64_t key = 0; key < 200000; ++key) {
    const float e = std::exp2(-140.0f + 270.0f * unit(key, 1)), w = std::exp2(-149.0f + 276.0f * unit(key, 2));
    expect_as_division(e, w, limit);
  }
}

}  // namespace
}  // namespace radiant
