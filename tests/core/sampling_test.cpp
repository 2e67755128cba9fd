#include <radiant/sampling.h>

#include <gtest/gtest.h>

namespace radiant {
namespace {

TEST(Sampling, WarpsRoundTrip) {
  for (int i = 1; i < 20; ++i) {
    for (int j = 1; j < 20; ++j) {
      const Vec2 u(i / 20.0f, j / 20.0f);
      const Vec2 a = cosine_hemisphere_to_square(square_to_cosine_hemisphere(u));
      EXPECT_NEAR(a.x, u.x, 1e-5f);
      EXPECT_NEAR(a.y, u.y, 1e-5f);
    }
  }
}

}  // namespace
}  // namespace radiant
