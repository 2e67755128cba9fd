// The inverses of include/radiant/sampling.h's warps that only the
// micro-benchmarks (micro_sampling_bench.cpp) use: the renderer never maps
// a direction back to the square. Each returns the square point that the
// forward warp maps to its argument.
#pragma once

#include <radiant/sampling.h>

#include <algorithm>
#include <cmath>

namespace radiant::bench {

// phi / (2 pi) in [0, 1).
inline float wrapped_phi01(Vec3 w) {
  float phi = std::atan2(w.y, w.x) * kInvTwoPi;
  if (phi < 0.0f) phi += 1.0f;
  return std::min(phi, kOneMinusEpsilon);
}

inline Vec2 uniform_hemisphere_to_square(Vec3 w) { return {w.z, wrapped_phi01(w)}; }

inline Vec2 uniform_sphere_to_square(Vec3 w) { return {(1.0f - w.z) * 0.5f, wrapped_phi01(w)}; }

inline Vec2 uniform_cone_to_square(Vec3 w, float one_minus_cos) {
  // 1 - cos(theta) from sin^2 / (1 + cos), accurate near the axis.
  const float omc = (w.x * w.x + w.y * w.y) / (1.0f + w.z);
  return {std::min(omc / one_minus_cos, kOneMinusEpsilon), wrapped_phi01(w)};
}

inline Vec2 power_cosine_to_square(Vec3 w, float exponent) {
  if (w.z <= 0.0f) return {0.0f, wrapped_phi01(w)};
  return {std::min(pow_one_minus(one_minus_cos_theta(w), exponent + 1.0f), kOneMinusEpsilon), wrapped_phi01(w)};
}

inline Vec2 uniform_triangle_to_square(Vec2 b) {
  const float su = 1.0f - b.x;
  return {su * su, su > 0.0f ? b.y / su : 0.0f};
}

}  // namespace radiant::bench
