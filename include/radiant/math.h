// Vectors, colours, rays and orthonormal frames used everywhere in radiant.
// World space is right-handed with y up. Directions in a local shading frame
// have the normal along +z, so cos(theta) = w.z.
#pragma once

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace radiant {

using Vec2 = glm::vec2;
using Vec3 = glm::vec3;
using Vec3d = glm::dvec3;
using Rgb = glm::vec3;  // linear RGB radiometric quantity

inline constexpr float kPi = 3.14159265358979323846f;
inline constexpr float kTwoPi = 2.0f * kPi;
inline constexpr float kInvPi = 1.0f / kPi;
inline constexpr float kInvTwoPi = 1.0f / kTwoPi;
inline constexpr float kInvFourPi = 1.0f / (4.0f * kPi);
inline constexpr float kInfinity = std::numeric_limits<float>::infinity();
// The largest float below one: keeps warped sample values in [0, 1).
inline constexpr float kOneMinusEpsilon = 0x1.fffffep-1f;

inline float radians(float degrees) { return degrees * (kPi / 180.0f); }
inline float sqr(float x) { return x * x; }
inline float safe_sqrt(float x) { return std::sqrt(std::max(0.0f, x)); }
inline float safe_acos(float x) { return std::acos(std::clamp(x, -1.0f, 1.0f)); }
inline float luminance(Rgb c) { return 0.2126f * c.x + 0.7152f * c.y + 0.0722f * c.z; }

// A Vec3 in memory read as three floats. Copied as a Vec3, g++ reads 8 + 4
// bytes, spills them and reloads the last 8, which the store buffer cannot
// forward: a stall of about 12 cycles (perf annotate: a third of make_hit on
// the box scene). For hot paths that read vertices or samples from memory.
inline Vec3 load_vec3(const Vec3& v) {
  const float* f = &v.x;
  return Vec3(f[0], f[1], f[2]);
}
inline float max_component(Rgb c) { return std::max(c.x, std::max(c.y, c.z)); }
inline bool is_black(Rgb c) { return c.x == 0.0f && c.y == 0.0f && c.z == 0.0f; }
inline bool is_finite(Vec3 v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// Mirror reflection of w about n (both pointing away from the surface):
// r = 2 (n.w) n - w.
inline Vec3 reflect(Vec3 w, Vec3 n) { return 2.0f * glm::dot(n, w) * n - w; }

// A ray o + t d with t in (tnear, tfar). d need not be normalised, but every
// direction radiant builds is.
struct Ray {
  Vec3 o{0.0f};
  Vec3 d{0.0f, 0.0f, 1.0f};
  float tnear = 0.0f;
  float tfar = kInfinity;
  unsigned mask = ~0u;  // geometry whose mask shares a bit is visible
};

// Ray masks: every surface carries kMaskSurface, emitters kMaskEmitter too,
// so an unshadowed query can look for emitters only.
inline constexpr unsigned kMaskSurface = 1u;
inline constexpr unsigned kMaskEmitter = 2u;

// An orthonormal basis (s, t, n). to_local maps world directions into the
// frame where n is +z.
struct Frame {
  Vec3 s{1, 0, 0}, t{0, 1, 0}, n{0, 0, 1};

  // Any tangent frame around n (Duff et al. 2017, "Building an Orthonormal
  // Basis, Revisited"): branch-free; it jumps where n.z changes sign.
  static Frame from_normal(Vec3 n);
  // The frame whose s axis is the part of `tangent` orthogonal to n; falls
  // back to from_normal when tangent is (nearly) parallel to n.
  static Frame from_normal_tangent(Vec3 n, Vec3 tangent);

  Vec3 to_local(Vec3 w) const { return {glm::dot(w, s), glm::dot(w, t), glm::dot(w, n)}; }
  Vec3 to_world(Vec3 w) const { return w.x * s + w.y * t + w.z * n; }
};

inline Frame Frame::from_normal(Vec3 n) {
  const float sign = std::copysign(1.0f, n.z);
  const float a = -1.0f / (sign + n.z);
  const float b = n.x * n.y * a;
  Frame f;
  f.s = Vec3(1.0f + sign * n.x * n.x * a, sign * b, -sign * n.x);
  f.t = Vec3(b, sign + n.y * n.y * a, -n.y);
  f.n = n;
  return f;
}

inline Frame Frame::from_normal_tangent(Vec3 n, Vec3 tangent) {
  const Vec3 s = tangent - glm::dot(tangent, n) * n;
  const float len = glm::length(s);
  if (!(len > 1e-6f)) return from_normal(n);
  Frame f;
  f.n = n;
  f.s = s / len;
  f.t = glm::cross(n, f.s);
  return f;
}

inline float max_abs_component(Vec3 p) { return std::max(std::abs(p.x), std::max(std::abs(p.y), std::abs(p.z))); }

// How far a ray origin is moved off a surface point p: 1e-4 (scene units),
// or, far from the origin, 2^-22 |p| (2 to 4 float ulps of p's largest
// coordinate), above the round-off of a hit point interpolated from
// coordinates of that magnitude (about 1.5 ulps) without jumping over nearby
// geometry: the former 1e-4 |p| moved rays 10 m at 1e5 (docs/robustness.md).
inline constexpr float kRelativeRayOffset = 0x1p-22f;
inline float ray_offset_scale(Vec3 p) { return std::max(1e-4f, kRelativeRayOffset * max_abs_component(p)); }

// Spawn point for a ray leaving a surface at p with geometric normal n on the
// side `side` (+1 along n, -1 against), ray_offset_scale(p) off it.
inline Vec3 offset_ray_origin(Vec3 p, Vec3 n, float side) { return p + (side * ray_offset_scale(p)) * n; }

}  // namespace radiant
