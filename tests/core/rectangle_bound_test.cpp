// The float spherical rectangle's accuracy test (rectangle_bound.h): the
// division-free form may only say "within" where the float bound does, so
// that within() decides as the bound does, on the terms of real samples
// (hostile viewpoints), on the same terms with the extents moved to put the
// bound within a few units in the last place of the threshold, and on
// random terms of every magnitude.
#include "core/rectangle_bound.h"

#include <radiant/hash.h>
#include <radiant/spherical.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace radiant {
namespace {

using rectangle_bound::Terms;

float unit_float(uint64_t key, uint32_t i) { return bits_to_unit_float(uint32_t(hash_values(key, i))); }

// Terms of real float samples: the unit square seen from viewpoints from
// straight above to nearly in its plane, near its edges and far away.
std::vector<Terms> sample_terms() {
  std::vector<Terms> out;
  const RectangleFrame frame(Vec3(0.0f), Vec3(1, 0, 0), Vec3(0, 1, 0));
  for (int v = 0; v < 400; ++v) {
    const float x = -3.0f + 7.0f * unit_float(v, 0), y = -3.0f + 7.0f * unit_float(v, 1);
    const float h = std::exp2(-14.0f + 18.0f * unit_float(v, 2));
    const SphericalRectangleF sr(frame, Vec3(x, y, h));
    if (!sr.valid() || sr.samples_in_double()) continue;
    for (int j = 0; j < 16; ++j) {
      Terms t;
      sr.float_sample_terms(Vec2(unit_float(v, 10 + j), unit_float(v, 40 + j)), &t);
      out.push_back(t);
    }
  }
  return out;
}

// t with w and l set so that the float bound's larger part lies k units in
// the last place from the threshold tolerance 2^24 (the other part below it).
Terms at_threshold(Terms t, int k, bool on_x) {
  const float limit = kFloatSampleTolerance * 0x1p24f;
  const auto bound_with = [&](float w, float l) {
    Terms s = t;
    s.w = w;
    s.l = l;
    return s;
  };
  // err_x and err_y as the bound computes them: the bound with w = l = 1.
  Terms x_only = bound_with(1.0f, std::numeric_limits<float>::max());
  Terms y_only = bound_with(std::numeric_limits<float>::max(), 1.0f);
  const float err_x = rectangle_bound::exact(x_only), err_y = rectangle_bound::exact(y_only);
  float w = err_x / limit, l = err_y / limit;
  for (int i = 0; i < std::abs(k); ++i) {
    const float towards = k > 0 ? 0.0f : std::numeric_limits<float>::max();
    if (on_x) w = std::nextafter(w, towards);
    else l = std::nextafter(l, towards);
  }
  if (on_x) l *= 4.0f;
  else w *= 4.0f;
  return bound_with(w, l);
}

// Random terms of every magnitude and sign, with zeros, infinities and NaN
// (odd keys: magnitudes within 2^-8 and 2^8, where the division-free form
// decides most of them).
Terms random_terms(uint64_t key) {
  float v[16];
  const float span = key % 2 ? 8.0f : 60.0f;
  for (uint32_t i = 0; i < 16; ++i) {
    const float m = std::exp2(-span + 2.0f * span * unit_float(key, 2 * i));
    const float r = unit_float(key, 2 * i + 1);
    v[i] = r < 0.02f ? 0.0f : r < 0.03f ? std::numeric_limits<float>::infinity()
                      : r < 0.04f ? std::numeric_limits<float>::quiet_NaN() : (r < 0.5f ? -m : m);
  }
  return {v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8], v[9], v[10], v[11], v[12], v[13], v[14], v[15]};
}

void expect_same_decision(const Terms& t, int* certified) {
  const bool exact = rectangle_bound::exact_within(t);
  const bool certain = rectangle_bound::certainly_within(t);
  *certified += certain;
  ASSERT_TRUE(!certain || exact) << "certified but the bound is " << rectangle_bound::exact(t);
  ASSERT_EQ(rectangle_bound::within(t), exact);
}

TEST(RectangleBound, DecidesAsTheFloatBoundOnRealSamples) {
  const auto terms = sample_terms();
  ASSERT_GT(terms.size(), 3000u);
  int certified = 0, within = 0;
  for (const Terms& t : terms) {
    expect_same_decision(t, &certified);
    within += rectangle_bound::exact_within(t);
  }
  // The division-free form decides nearly every sample the bound accepts.
  EXPECT_GT(within, int(terms.size()) / 2);
  EXPECT_GE(certified, within - within / 100);
}

TEST(RectangleBound, DecidesAsTheFloatBoundAtTheThreshold) {
  const auto terms = sample_terms();
  int certified = 0, accepted = 0, rejected = 0;
  for (size_t i = 0; i < terms.size(); i += 7)
    for (bool on_x : {true, false})
      for (int k = -8; k <= 8; ++k) {
        const Terms t = at_threshold(terms[i], k, on_x);
        expect_same_decision(t, &certified);
        (rectangle_bound::exact_within(t) ? accepted : rejected) += 1;
      }
  // Both decisions occur within those few units in the last place.
  EXPECT_GT(accepted, 100);
  EXPECT_GT(rejected, 100);
}

TEST(RectangleBound, DecidesAsTheFloatBoundOnRandomTerms) {
  int certified = 0;
  for (uint64_t key = 0; key < 200000; ++key) expect_same_decision(random_terms(key), &certified);
  EXPECT_GT(certified, 10);
}

}  // namespace
}  // namespace radiant
