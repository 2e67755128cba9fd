// SphericalRectangleF (float, cached frame) against SphericalRectangle (the
// double reference) over hostile configurations: the same square point must
// give the same point on the rectangle and the same solid angle (so the same
// pdf), within stated tolerances.
#include <radiant/hash.h>
#include <radiant/spherical.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

namespace radiant {
namespace {

struct Config {
  const char* name;
  Vec3 origin, corner, ex, ey;
};

// A rectangle frame tilted away from the axes, so that the projections are
// not exact in float.
Vec3 tilt(Vec3 v) {
  const Vec3 a = glm::normalize(Vec3(1, 0.2f, 0.3f));
  const Vec3 b = glm::normalize(glm::cross(a, Vec3(0, 1, 0)));
  const Vec3 c = glm::cross(a, b);
  return v.x * a + v.y * b + v.z * c;
}

// The unit square [0,1]^2 at z = 0 (tilted), seen from local (x, y, z), or a
// w x l rectangle.
Config local(const char* name, Vec3 o, float w = 1, float l = 1) {
  return {name, tilt(o), Vec3(0.0f), tilt(Vec3(w, 0, 0)), tilt(Vec3(0, l, 0))};
}

std::vector<Config> configs() {
  return {
      local("front", Vec3(0.3f, 0.6f, 1.0f)),
      local("close-centre", Vec3(0.5f, 0.5f, 0.01f)),
      // Nearly in the light's plane: outside (a sliver) and above it.
      local("plane-outside-1e-4", Vec3(2.0f, 0.5f, 1e-4f)),
      local("plane-outside-1e-2", Vec3(-1.5f, 0.3f, 1e-2f)),
      local("plane-inside-1e-4", Vec3(0.4f, 0.7f, 1e-4f)),
      // Very far: on the axis (double path below 1e-3 sr) and off the axis.
      local("far-20", Vec3(0.5f, 0.5f, 20.0f)),
      local("far-31", Vec3(0.5f, 0.5f, 31.0f)),
      local("far-1000", Vec3(0.5f, 0.5f, 1000.0f)),
      local("far-off-axis", Vec3(15.0f, -8.0f, 3.0f)),
      // Tiny and huge lights.
      local("tiny-1e-3", Vec3(0.0f, 0.0f, 1.0f), 1e-3f, 1e-3f),
      local("small-0.05", Vec3(0.02f, 0.01f, 1.0f), 0.05f, 0.05f),
      local("huge-1e3", Vec3(400.0f, 550.0f, 1.0f), 1e3f, 1e3f),
      local("huge-1e3-grazing", Vec3(-10.0f, 500.0f, 0.05f), 1e3f, 1e3f),
      local("strip", Vec3(5.0f, 0.0f, 0.5f), 10.0f, 0.01f),
      // Near an edge and a corner, just above the plane.
      local("edge", Vec3(-1e-3f, 0.5f, 1e-3f)),
      local("corner", Vec3(-1e-3f, -1e-3f, 1e-3f)),
      local("corner-inside", Vec3(1e-3f, 1e-3f, 1e-3f)),
      // Grazing: far along the plane, low above it.
      local("grazing", Vec3(6.0f, 0.5f, 0.05f)),
      local("grazing-diagonal", Vec3(-4.0f, -3.0f, 0.02f)),
      // Scene scales far from metres (r^3 beyond float range in metres).
      local("front-1e15", Vec3(0.3e15f, 0.6e15f, 1e15f), 1e15f, 1e15f),
      local("front-1e-15", Vec3(0.3e-15f, 0.6e-15f, 1e-15f), 1e-15f, 1e-15f),
  };
}

Vec2 hashed_square(int i) {
  const uint64_t h = hash_values(uint64_t(i), 0x5e11u);
  return {bits_to_unit_float(uint32_t(h)), bits_to_unit_float(uint32_t(h >> 32))};
}

// The square points: hashed ones and the corners and edge midpoints.
std::vector<Vec2> square_points() {
  std::vector<Vec2> u;
  for (float a : {0.0f, 0.5f, kOneMinusEpsilon})
    for (float b : {0.0f, 0.5f, kOneMinusEpsilon}) u.push_back({a, b});
  for (int i = 0; i < 4000; ++i) u.push_back(hashed_square(i));
  return u;
}

struct Errors {
  double solid_angle = 0;  // relative
  double s = 0, t = 0;     // along ex and ey, in units of |ex|, |ey|
  double direction = 0;    // radians, beyond the reference's float resolution
  double in_double = 0;    // the share of samples made in double
};

Errors compare(const Config& c) {
  const RectangleFrame frame(c.corner, c.ex, c.ey);
  const SphericalRectangleF fast(frame, c.origin);
  const SphericalRectangle ref(c.origin, c.corner, c.ex, c.ey);
  Errors e;
  e.solid_angle = std::abs(double(fast.solid_angle()) - ref.solid_angle()) / ref.solid_angle();
  const Vec3d ex(c.ex), ey(c.ey), o(c.origin);
  const auto points = square_points();
  for (Vec2 u : points) {
    const Vec3d pf(fast.sample(u)), pr(ref.sample(u));
    const Vec3d d = pf - pr;
    e.s = std::max(e.s, std::abs(glm::dot(d, ex)) / glm::dot(ex, ex));
    e.t = std::max(e.t, std::abs(glm::dot(d, ey)) / glm::dot(ey, ey));
    const Vec3d wf = glm::normalize(pf - o), wr = glm::normalize(pr - o);
    // Less the float resolution of the reference's point seen from o.
    const double resolution = 8.0 * 0x1p-24 * glm::length(pr) / glm::length(pr - o);
    e.direction = std::max(e.direction, glm::length(glm::cross(wf, wr)) - resolution);
    bool in_double = false;
    fast.sample(u, &in_double);
    e.in_double += in_double ? 1.0 / double(points.size()) : 0.0;
  }
  return e;
}

// Tolerances: the solid angle (so the pdf, 1 / solid angle) to 5e-5
// relative, the point to 1e-3 of the rectangle's extent along either edge,
// the direction to 2e-4 rad beyond the float resolution of the reference's
// point (8 units of 2^-24 of its coordinates over its distance from the
// viewpoint: 1e-3 rad for a viewpoint 1e-4 from the light).
constexpr double kSolidAngleTolerance = 5e-5;
constexpr double kExtentTolerance = 1e-3;
constexpr double kDirectionTolerance = 2e-4;

TEST(SphericalRectangleF, MatchesTheDoubleReferenceOnHostileConfigurations) {
  for (const Config& c : configs()) {
    const SphericalRectangle ref(c.origin, c.corner, c.ex, c.ey);
    ASSERT_GT(ref.solid_angle(), 0.0) << c.name;
    const Errors e = compare(c);
    const SphericalRectangleF fast(RectangleFrame(c.corner, c.ex, c.ey), c.origin);
    SCOPED_TRACE(::testing::Message() << c.name << ": solid angle " << ref.solid_angle() << " sr ("
                                      << e.in_double << " of the samples in double), errors "
                                      << e.solid_angle << " rel, s " << e.s << ", t " << e.t << ", direction "
                                      << e.direction << " rad");
    // RADIANT_SPHERICAL_TABLE=1 prints the errors (docs/lights.md quotes them).
    if (std::getenv("RADIANT_SPHERICAL_TABLE")) {
      std::printf("| %s | %.3g | %.3g | %.2g | %.2g | %.2g | %.2g |\n", c.name, ref.solid_angle(), e.in_double,
                  e.solid_angle, e.s, e.t, e.direction);
    }
    EXPECT_LE(e.solid_angle, kSolidAngleTolerance);
    EXPECT_LE(e.s, kExtentTolerance);
    EXPECT_LE(e.t, kExtentTolerance);
    EXPECT_LE(e.direction, kDirectionTolerance);
  }
}

TEST(SphericalRectangleF, SolidAngleIsZeroInThePlaneAndPointsStayOnTheRectangle) {
  const RectangleFrame frame(Vec3(0.0f), Vec3(1, 0, 0), Vec3(0, 1, 0));
  EXPECT_FALSE(SphericalRectangleF(frame, Vec3(2, 0.5f, 0)).valid());
  EXPECT_EQ(rectangle_solid_angle(frame, Vec3(2, 0.5f, 0)), 0.0f);
  for (const Config& c : configs()) {
    const RectangleFrame f(c.corner, c.ex, c.ey);
    const SphericalRectangleF fast(f, c.origin);
    EXPECT_EQ(rectangle_solid_angle(f, c.origin), fast.solid_angle()) << c.name;
    const Vec3 n(glm::normalize(glm::cross(Vec3d(c.ex), Vec3d(c.ey))));  // double: 1e-15 edges
    for (Vec2 u : square_points()) {
      const Vec3 p = fast.sample(u);
      ASSERT_TRUE(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) << c.name;
      // Within 8 units of 2^-24 of the coordinates' magnitude (metres).
      const Vec3 d = p - c.corner;
      const float ex = glm::length(c.ex), ey = glm::length(c.ey);
      const float tol = 8.0f * 0x1p-24f * (glm::length(c.corner) + ex + ey);
      EXPECT_NEAR(glm::dot(d, n), 0.0f, tol) << c.name;
      EXPECT_GE(glm::dot(d, c.ex) / ex, -tol) << c.name;
      EXPECT_LE(glm::dot(d, c.ex) / ex, ex + tol) << c.name;
      EXPECT_GE(glm::dot(d, c.ey) / ey, -tol) << c.name;
      EXPECT_LE(glm::dot(d, c.ey) / ey, ey + tol) << c.name;
    }
  }
}

}  // namespace
}  // namespace radiant
