// The order-2 spherical-harmonics projection of environment maps
// (src/lights/environment_sh.cpp, Ramamoorthi and Hanrahan 2001) against
// quadrature done here: the basis is orthonormal, the texel integrals are
// exact, a constant map projects to exactly its constant, polynomial maps
// to their coefficients, and the closed-form irradiance of an order <= 2
// function is its clamped-cosine integral.
#include "lights/environment_sh.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>
#include <vector>

namespace radiant {
namespace {

// Gauss-Legendre nodes and weights on [a, b] (Newton on P_n).
struct Rule {
  std::vector<double> x, w;
};
Rule gauss_legendre(int n, double a, double b) {
  Rule r;
  for (int i = 0; i < n; ++i) {
    double t = std::cos(M_PI * (i + 0.75) / (n + 0.5)), dp = 0.0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1.0, p1 = t;
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2.0 * k - 1.0) * t * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = n * (t * p1 - p0) / (t * t - 1.0);
      const double step = p1 / dp;
      t -= step;
      if (std::abs(step) < 1e-15) break;
    }
    r.x.push_back(0.5 * (a + b) + 0.5 * (b - a) * t);
    r.w.push_back((b - a) / ((1.0 - t * t) * dp * dp));
  }
  return r;
}

Vec3d direction(double theta, double phi) {
  return {std::sin(theta) * std::sin(phi), std::cos(theta), -std::sin(theta) * std::cos(phi)};
}

// int over theta in [t0, t1], phi in [p0, p1] of g(w) dw, Gauss-Legendre
// with n x n points (smooth integrands: exact to round-off).
Vec3d cell_quadrature(const std::function<Vec3d(Vec3d)>& g, double t0, double t1, double p0, double p1, int n) {
  const Rule rt = gauss_legendre(n, t0, t1), rp = gauss_legendre(n, p0, p1);
  Vec3d sum(0.0);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) sum += rt.w[i] * rp.w[j] * std::sin(rt.x[i]) * g(direction(rt.x[i], rp.x[j]));
  return sum;
}

TEST(EnvironmentSh, BasisIsOrthonormal) {
  for (int i = 0; i < EnvironmentSh::kCount; ++i)
    for (int j = 0; j < EnvironmentSh::kCount; ++j) {
      const auto g = [&](Vec3d w) {
        const auto y = EnvironmentSh::basis(w);
        return Vec3d(y[size_t(i)] * y[size_t(j)]);
      };
      EXPECT_NEAR(cell_quadrature(g, 0.0, M_PI, 0.0, 2.0 * M_PI, 24).x, i == j ? 1.0 : 0.0, 1e-12) << i << ", " << j;
    }
}

TEST(EnvironmentSh, ConstantMapProjectsToExactlyItsConstant) {
  const Rgb c(0.6f, 1.5f, 0.25f);
  for (const auto& [w, h] : {std::pair{1, 1}, std::pair{16, 8}, std::pair{333, 77}}) {
    const std::vector<Rgb> texels(size_t(w) * size_t(h), c);
    const EnvironmentSh sh = EnvironmentSh::project(w, h, texels);
    const Vec3d c0 = sh.coefficients()[0];
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(c0[k], double(c[k]) * std::sqrt(4.0 * M_PI), 1e-12);
    for (int i = 1; i < EnvironmentSh::kCount; ++i)
      EXPECT_LT(glm::length(sh.coefficients()[size_t(i)]), 1e-12) << w << "x" << h << ", coefficient " << i;
    // So G is the constant, and U_G is the constant environment's pi L.
    for (const Vec3d n : {Vec3d(0, 1, 0), glm::normalize(Vec3d(0.3, -0.5, 0.8)), Vec3d(1, 0, 0)}) {
      const Vec3d e = sh.irradiance(n), g = sh.radiance(n);
      for (int k = 0; k < 3; ++k) {
        EXPECT_NEAR(e[k], M_PI * double(c[k]), 1e-12);
        EXPECT_NEAR(g[k], double(c[k]), 1e-12);
      }
    }
  }
}

TEST(EnvironmentSh, TexelIntegralsAreExact) {
  // A random 7 x 5 map: each texel's coefficient integrals by quadrature.
  const int w = 7, h = 5;
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0.0f, 4.0f);
  std::vector<Rgb> texels;
  for (int i = 0; i < w * h; ++i) texels.emplace_back(u(rng), u(rng), u(rng));
  const EnvironmentSh sh = EnvironmentSh::project(w, h, texels);
  for (int i = 0; i < EnvironmentSh::kCount; ++i) {
    Vec3d expected(0.0);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const auto g = [&](Vec3d d) { return Vec3d(EnvironmentSh::basis(d)[size_t(i)]); };
        expected += Vec3d(texels[size_t(y * w + x)]) *
                    cell_quadrature(g, M_PI * y / h, M_PI * (y + 1) / h, 2 * M_PI * x / w, 2 * M_PI * (x + 1) / w, 8).x;
      }
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(sh.coefficients()[size_t(i)][k], expected[k], 1e-12) << "coefficient " << i;
  }
}

// Random coefficients of order <= `order` (one value per channel).
EnvironmentSh::Coefficients random_coefficients(int order, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  EnvironmentSh::Coefficients c{};
  const int count = (order + 1) * (order + 1);
  for (int i = 0; i < count; ++i) c[size_t(i)] = Vec3d(u(rng), u(rng), u(rng));
  c[0] += Vec3d(4.0);
  return c;
}

TEST(EnvironmentSh, PolynomialMapsProjectToTheirCoefficients) {
  // A texel map of an order-1 or order-2 polynomial P (each texel P's mean
  // over its cell, by quadrature) is piecewise constant, not P: its
  // projection differs from P's coefficients by the texels' second-order
  // error, which falls 4x per doubling of the resolution.
  for (int order : {1, 2}) {
    const EnvironmentSh p(random_coefficients(order, 11 + order));
    double previous = 0.0;
    for (int h : {32, 64, 128}) {
      const int w = 2 * h;
      std::vector<Rgb> texels;
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
          const double t0 = M_PI * y / h, t1 = M_PI * (y + 1) / h, p0 = 2 * M_PI * x / w, p1 = 2 * M_PI * (x + 1) / w;
          const auto g = [&](Vec3d d) { return p.radiance(d); };
          texels.emplace_back(cell_quadrature(g, t0, t1, p0, p1, 3) / ((std::cos(t0) - std::cos(t1)) * (p1 - p0)));
        }
      const EnvironmentSh sh = EnvironmentSh::project(w, h, texels);
      double error = 0.0;
      for (int i = 0; i < EnvironmentSh::kCount; ++i)
        error = std::max(error, glm::length(sh.coefficients()[size_t(i)] - p.coefficients()[size_t(i)]));
      std::printf("  order %d, %dx%d: largest coefficient error %.3e\n", order, w, h, error);
      EXPECT_LT(error, 4.0 / double(h * h)) << order << ", " << h;
      if (previous > 0.0) EXPECT_NEAR(previous / error, 4.0, 0.5) << "not second order: " << order << ", " << h;
      previous = error;
    }
  }
}

TEST(EnvironmentSh, IrradianceIsTheClampedCosineIntegralOfThePolynomial) {
  // int G(u) max(0, n . u) du by quadrature over the hemisphere about n
  // (a frame with n as its pole, so that the integrand is smooth).
  for (int order : {0, 1, 2}) {
    const EnvironmentSh sh(random_coefficients(order, 5 + order));
    for (const Vec3d n : {Vec3d(0, 1, 0), Vec3d(0, -1, 0), glm::normalize(Vec3d(0.4, 0.2, -0.9)),
                          glm::normalize(Vec3d(-1, 0.1, 0.3))}) {
      const Vec3d a = glm::normalize(glm::cross(n, std::abs(n.x) > 0.9 ? Vec3d(0, 1, 0) : Vec3d(1, 0, 0)));
      const Vec3d b = glm::cross(n, a);
      const Rule rt = gauss_legendre(16, 0.0, M_PI / 2), rp = gauss_legendre(16, 0.0, 2 * M_PI);
      Vec3d expected(0.0);
      for (int i = 0; i < 16; ++i)
        for (int j = 0; j < 16; ++j) {
          const double t = rt.x[i], ph = rp.x[j];
          const Vec3d u = std::cos(t) * n + std::sin(t) * (std::cos(ph) * a + std::sin(ph) * b);
          expected += rt.w[i] * rp.w[j] * std::sin(t) * std::cos(t) * sh.radiance(u);
        }
      const Vec3d e = sh.irradiance(n);
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(e[k], expected[k], 1e-10) << "order " << order;
    }
  }
}

}  // namespace
}  // namespace radiant
