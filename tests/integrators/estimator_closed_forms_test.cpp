// The closed forms the estimator tests rely on, checked against the worked
// examples of CLOSED_FORMS.md and against brute-force quadrature.
#include <gtest/gtest.h>

#include "support/closed_forms.h"

#include <algorithm>
#include <cmath>

namespace radiant::test {
namespace {

double deg(double d) { return d * M_PI / 180.0; }

TEST(EstimatorClosedForms, SphereIrradianceMatchesSnyderExamples) {
  EXPECT_NEAR(sphere_irradiance(1, 1, 2, 0.0), M_PI / 4, 1e-9);
  EXPECT_NEAR(sphere_irradiance(1, 1, 2, deg(75)), 0.221201, 1e-6);
  EXPECT_NEAR(sphere_irradiance(1, 1, 2, deg(90)), 0.0905861, 1e-7);
  EXPECT_NEAR(sphere_irradiance(1, 1, 2, deg(100)), 0.0354490, 1e-7);
  EXPECT_NEAR(sphere_irradiance(1, 1, 2, deg(110)), 0.00675307, 1e-8);
  EXPECT_EQ(sphere_irradiance(1, 1, 2, deg(121)), 0.0);
  // Continuous where the formula changes branch (theta = 60 and 120 degrees).
  EXPECT_NEAR(sphere_irradiance(1, 1, 2, deg(60) - 1e-9), sphere_irradiance(1, 1, 2, deg(60) + 1e-9), 1e-7);
  EXPECT_NEAR(sphere_irradiance(1, 1, 2, deg(120) - 1e-9), 0.0, 1e-7);
}

TEST(EstimatorClosedForms, PolygonIrradianceMatchesUnitSquareExamples) {
  const auto square = [](double h) {
    return std::vector<DVec3>{{-0.5, h, -0.5}, {0.5, h, -0.5}, {0.5, h, 0.5}, {-0.5, h, 0.5}};
  };
  const DVec3 x(0.0), n(0, 1, 0);
  EXPECT_NEAR(polygon_irradiance(1, square(1.0), x, n), 0.752275, 1e-6);
  EXPECT_NEAR(polygon_irradiance(1, square(0.5), x, n), 1.740840, 1e-6);
  EXPECT_NEAR(polygon_irradiance(1, square(2.0), x, n), 0.230837, 1e-6);
  // Orientation does not matter.
  auto rev = square(1.0);
  std::reverse(rev.begin(), rev.end());
  EXPECT_NEAR(polygon_irradiance(1, rev, x, n), 0.752275, 1e-6);
}

// E = int_A L cos(theta_x) cos(theta_l) / r^2 dA over the part of a
// parallelogram above the receiver's horizon, by the midpoint rule.
double brute_force_parallelogram(DVec3 corner, DVec3 eu, DVec3 ev, DVec3 x, DVec3 n, int m) {
  const DVec3 nl = glm::normalize(glm::cross(eu, ev));
  const double area = glm::length(glm::cross(eu, ev));
  double sum = 0.0;
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j) {
      const DVec3 p = corner + eu * ((i + 0.5) / m) + ev * ((j + 0.5) / m);
      const DVec3 d = p - x;
      const double r2 = glm::dot(d, d);
      const DVec3 w = d / std::sqrt(r2);
      const double cx = glm::dot(n, w);
      if (cx <= 0.0) continue;
      sum += cx * std::abs(glm::dot(nl, w)) / r2;
    }
  return sum * area / (double(m) * m);
}

TEST(EstimatorClosedForms, ClippedPolygonMatchesQuadratureWhenStraddlingTheHorizon) {
  // A vertical quad crossing the receiver's horizon, and a tilted receiver.
  const DVec3 corner(-0.4, -0.3, 0.8), eu(0.9, 0, 0), ev(0, 1.1, 0.2);
  const std::vector<DVec3> poly = {corner, corner + eu, corner + eu + ev, corner + ev};
  for (const DVec3 n : {DVec3(0, 1, 0), glm::normalize(DVec3(0.3, 1, -0.2))}) {
    const double e = polygon_irradiance(1, poly, DVec3(0.0), n);
    const double q = brute_force_parallelogram(corner, eu, ev, DVec3(0.0), n, 2000);
    EXPECT_GT(e, 0.05);
    EXPECT_NEAR(e, q, 2e-3 * q);
    // Without clipping the signed sum is wrong: the test would see it.
    double unclipped = 0.0;
    for (size_t i = 0; i < 4; ++i) {
      const DVec3 a = glm::normalize(poly[i]), b = glm::normalize(poly[(i + 1) % 4]);
      const DVec3 c = glm::cross(a, b);
      unclipped += std::atan2(glm::length(c), glm::dot(a, b)) * glm::dot(n, glm::normalize(c));
    }
    EXPECT_GT(std::abs(0.5 * std::abs(unclipped) - q), 0.01 * q);
  }
}

TEST(EstimatorClosedForms, PhongAlbedoMatchesExamplesAndQuadrature) {
  EXPECT_NEAR(normalized_phong_albedo(1, deg(30)), 0.880843, 1e-6);
  EXPECT_NEAR(normalized_phong_albedo(1, deg(60)), 0.608998, 1e-6);
  EXPECT_NEAR(normalized_phong_albedo(10, deg(30)), 0.866029, 1e-6);
  EXPECT_NEAR(normalized_phong_albedo(10, deg(60)), 0.504736, 1e-6);
  EXPECT_NEAR(normalized_phong_albedo(10, deg(85)), 0.171275, 1e-6);
  // Quadrature of (p+2)/(2 pi) max(0, r.u)^p cos over the hemisphere, p 7, 45 degrees.
  const int p = 7;
  const double t = deg(45);
  const DVec3 r(-std::sin(t), 0, std::cos(t));  // mirror of the view direction
  double sum = 0.0;
  const int m = 1500;
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j) {
      const double z = (i + 0.5) / m, phi = 2 * M_PI * (j + 0.5) / m;
      const double s = std::sqrt(1 - z * z);
      const DVec3 u(s * std::cos(phi), s * std::sin(phi), z);
      const double c = std::max(0.0, glm::dot(r, u));
      sum += (p + 2) / (2 * M_PI) * std::pow(c, p) * z;
    }
  EXPECT_NEAR(normalized_phong_albedo(p, t), sum * 2 * M_PI / (double(m) * m), 1e-4);
}

}  // namespace
}  // namespace radiant::test
