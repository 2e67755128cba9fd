#include <radiant/hash.h>
#include <radiant/sampling.h>
#include <radiant/spherical.h>

#include "lights/light_test_support.h"

#include <gtest/gtest.h>

namespace radiant {
namespace {

Vec2 hashed_square(int i, uint64_t seed) {
  const uint64_t h = hash_values(uint64_t(i), seed);
  return {bits_to_unit_float(uint32_t(h)), bits_to_unit_float(uint32_t(h >> 32))};
}

struct Rect {
  const char* name;
  Vec3 origin, corner, ex, ey;
};

// Ex and ey orthogonal; the origin in front, off to a side, nearly in the
// plane, and close to a large rectangle.
std::vector<Rect> rects() {
  const Vec3 a = glm::normalize(Vec3(1, 0.2f, 0.3f));
  const Vec3 b = glm::normalize(glm::cross(a, Vec3(0, 1, 0)));
  return {
      {"front", Vec3(0.2f, 0.3f, 0), Vec3(-0.5f, -0.4f, 1), Vec3(1.5f, 0, 0), Vec3(0, 0.8f, 0)},
      {"tilted", Vec3(0.1f, -0.2f, 0.4f), Vec3(0.5f, 1.0f, -0.3f), 0.7f * a, 1.3f * b},
      {"grazing", Vec3(3, 0.5f, 0.02f), Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)},
      {"close", Vec3(0.3f, 0.4f, -0.3f), Vec3(-2, -2, 0), Vec3(4, 0, 0), Vec3(0, 4, 0)},
  };
}

double two_triangle_solid_angle(const Rect& r) {
  const Vec3 c = r.corner, far = r.corner + r.ex + r.ey;
  return triangle_solid_angle(r.origin, c, c + r.ex, far) + triangle_solid_angle(r.origin, c, far, c + r.ey);
}

TEST(SphericalRectangle, SolidAngleMatchesTwoTriangles) {
  for (const Rect& r : rects()) {
    const SphericalRectangle sr(r.origin, r.corner, r.ex, r.ey);
    EXPECT_NEAR(sr.solid_angle(), two_triangle_solid_angle(r), 1e-5 * two_triangle_solid_angle(r)) << r.name;
  }
  // A small rectangle: A cos / d^2.
  const SphericalRectangle tiny(Vec3(0.0f), Vec3(-5e-4f, -5e-4f, 10), Vec3(1e-3f, 0, 0), Vec3(0, 1e-3f, 0));
  EXPECT_NEAR(tiny.solid_angle(), 1e-6 / 100.0, 1e-3 * 1e-8);
  // The origin in the rectangle's plane sees nothing.
  EXPECT_FALSE(SphericalRectangle(Vec3(2, 0, 0), Vec3(0.0f), Vec3(1, 0, 0), Vec3(0, 1, 0)).valid());
}

TEST(SphericalRectangle, MapsOntoTheRectangleAndRoundTrips) {
  for (const Rect& r : rects()) {
    const SphericalRectangle sr(r.origin, r.corner, r.ex, r.ey);
    const Vec3 n = glm::normalize(glm::cross(r.ex, r.ey));
    for (int i = 0; i < 500; ++i) {
      const Vec2 u = hashed_square(i, 1);
      const Vec3 p = sr.sample(u);
      const Vec3 d = p - r.corner;
      EXPECT_NEAR(glm::dot(d, n), 0.0f, 1e-5f) << r.name;
      const float s = glm::dot(d, r.ex) / glm::dot(r.ex, r.ex), t = glm::dot(d, r.ey) / glm::dot(r.ey, r.ey);
      EXPECT_GE(s, -1e-5f);
      EXPECT_LE(s, 1.0f + 1e-5f);
      EXPECT_GE(t, -1e-5f);
      EXPECT_LE(t, 1.0f + 1e-5f);
      const Vec2 back = sr.invert(p);
      EXPECT_NEAR(back.x, u.x, 2e-4f) << r.name << " " << i;
      EXPECT_NEAR(back.y, u.y, 2e-4f) << r.name << " " << i;
    }
  }
}

TEST(SphericalRectangle, Chi2UniformInSolidAngle) {
  test::Chi2Options options;
  options.tests = int(rects().size());
  options.sub = 32;
  for (const Rect& r : rects()) {
    const SphericalRectangle sr(r.origin, r.corner, r.ex, r.ey);
    // The rectangle may face away from the origin: the map wants it facing.
    const Vec3 n = glm::normalize(glm::cross(r.ex, r.ey));
    const auto flipped = glm::dot(r.origin - r.corner, n) > 0.0f
                             ? test::parallelogram_map(r.corner, r.ex, r.ey, r.origin)
                             : test::parallelogram_map(r.corner, r.ey, r.ex, r.origin);
    const auto sample = [&](Vec2 u, float) -> std::optional<Vec3> {
      return flipped.forward(glm::normalize(sr.sample(u) - r.origin));
    };
    const auto pdf = [&](Vec3 w2) -> double {
      const auto m = flipped.inverse(w2);
      return m ? m->jacobian / sr.solid_angle() : 0.0;
    };
    const auto result = test::chi2_test(sample, pdf, options);
    EXPECT_TRUE(result.passed) << r.name << "\n" << result.report;
  }
}

struct Tri {
  const char* name;
  Vec3 origin, p0, p1, p2;
};

std::vector<Tri> tris() {
  return {
      {"front", Vec3(0.0f), Vec3(-1, -1, 2), Vec3(1.5f, -0.5f, 2.5f), Vec3(0, 1, 1.5f)},
      {"thin", Vec3(0.0f), Vec3(-1, 0, 2), Vec3(1, 0.05f, 2), Vec3(0.2f, 0.1f, 2)},
      {"wide", Vec3(0.1f, 0.1f, 0.3f), Vec3(-3, -3, 0), Vec3(3, -3, 0), Vec3(0, 4, 0)},
      {"small", Vec3(0.0f), Vec3(0, 0, 50), Vec3(0.1f, 0, 50), Vec3(0, 0.1f, 50)},
  };
}

TEST(SphericalTriangle, SolidAngle) {
  // The octant: pi / 2.
  EXPECT_NEAR(SphericalTriangle(Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)).solid_angle(), M_PI / 2, 1e-6);
  // A small triangle: A cos / d^2.
  EXPECT_NEAR(triangle_solid_angle(Vec3(0.0f), Vec3(0, 0, 50), Vec3(0.1f, 0, 50), Vec3(0, 0.1f, 50)),
              0.005 / 2500.0, 1e-4 * 0.005 / 2500.0);
}

TEST(SphericalTriangle, MapsOntoTheTriangleAndRoundTrips) {
  for (const Tri& t : tris()) {
    const SphericalTriangle st = SphericalTriangle::from_points(t.origin, t.p0, t.p1, t.p2);
    for (int i = 0; i < 500; ++i) {
      const Vec2 u = hashed_square(i, 2);
      const Vec3 w = st.sample(u);
      EXPECT_NEAR(glm::length(w), 1.0f, 1e-5f);
      const auto hit = test::hit_triangle(t.p0, t.p1, t.p2, t.origin, w, 0);
      // Directions on the boundary may miss by round-off: nudge towards the centroid.
      if (!hit) {
        const Vec3 c = glm::normalize((t.p0 + t.p1 + t.p2) / 3.0f - t.origin);
        EXPECT_TRUE(test::hit_triangle(t.p0, t.p1, t.p2, t.origin, glm::normalize(w + 1e-4f * (c - w)), 0))
            << t.name << " " << i;
      }
      const Vec2 back = st.invert(w);
      EXPECT_NEAR(back.x, u.x, 2e-3f) << t.name << " " << i;
      EXPECT_NEAR(back.y, u.y, 2e-3f) << t.name << " " << i;
    }
  }
}

TEST(SphericalTriangle, Chi2UniformInSolidAngle) {
  test::Chi2Options options;
  options.tests = int(tris().size());
  for (const Tri& t : tris()) {
    const SphericalTriangle st = SphericalTriangle::from_points(t.origin, t.p0, t.p1, t.p2);
    const Vec3 n = glm::cross(t.p1 - t.p0, t.p2 - t.p0);
    const std::vector<Vec3> facing = glm::dot(t.origin - t.p0, n) > 0.0f ? std::vector<Vec3>{t.p0, t.p1, t.p2}
                                                                         : std::vector<Vec3>{t.p0, t.p2, t.p1};
    const auto map = test::triangles_map(facing, t.origin);
    const auto sample = [&](Vec2 u, float) -> std::optional<Vec3> { return map.forward(st.sample(u)); };
    const auto pdf = [&](Vec3 w2) -> double {
      const auto m = map.inverse(w2);
      return m ? m->jacobian / st.solid_angle() : 0.0;
    };
    const auto result = test::chi2_test(sample, pdf, options);
    EXPECT_TRUE(result.passed) << t.name << "\n" << result.report;
  }
}

TEST(SphericalTriangle, Chi2RejectsAreaSampling) {
  // Uniform area sampling of the wide triangle judged as uniform solid
  // angle must fail.
  const Tri t = tris()[2];
  const SphericalTriangle st = SphericalTriangle::from_points(t.origin, t.p0, t.p1, t.p2);
  const auto map = test::triangles_map({t.p0, t.p1, t.p2}, t.origin);
  const auto sample = [&](Vec2 u, float) -> std::optional<Vec3> {
    const Vec2 b = square_to_uniform_triangle(u);
    return map.forward(glm::normalize((1 - b.x - b.y) * t.p0 + b.x * t.p1 + b.y * t.p2 - t.origin));
  };
  const auto pdf = [&](Vec3 w2) -> double {
    const auto m = map.inverse(w2);
    return m ? m->jacobian / st.solid_angle() : 0.0;
  };
  EXPECT_FALSE(test::chi2_test(sample, pdf, {}).passed);
}

}  // namespace
}  // namespace radiant
