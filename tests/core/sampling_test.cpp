// The warps and distributions of sampling.h, each on its own: round trips
// (sample then invert, and invert then sample), densities that integrate to
// one, chi-square tests of every sampler against its own density, and the
// piecewise-constant distributions against inverses of their weights built
// here in double (not through the class).
#include <radiant/hash.h>
#include <radiant/sampling.h>

#include "support/stats.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numeric>
#include <optional>
#include <vector>

namespace radiant {
namespace {

using test::Chi2Options;
using test::Chi2Result;

Vec2 hashed_square(uint64_t i, uint64_t salt) {
  const uint64_t h = hash_values(i, salt);
  return {bits_to_unit_float(uint32_t(h)), bits_to_unit_float(uint32_t(h >> 32))};
}

// A direction warp: sample, its inverse and its (solid-angle) density.
struct DirectionWarp {
  std::string name;
  std::function<Vec3(Vec2)> sample;
  std::function<Vec2(Vec3)> inverse;
  std::function<double(Vec3)> pdf;
  // 1 - cos of the support's edge about +z (2: the whole sphere), and
  // whether the chi-square grid resolves the density.
  double support_omc = 2.0;
  bool chi2 = true;
};

std::vector<DirectionWarp> direction_warps() {
  std::vector<DirectionWarp> w;
  w.push_back({"uniform hemisphere", square_to_uniform_hemisphere, uniform_hemisphere_to_square,
               [](Vec3 v) { return double(uniform_hemisphere_pdf(v)); }, 1.0});
  w.push_back({"uniform sphere", square_to_uniform_sphere, uniform_sphere_to_square,
               [](Vec3) { return double(uniform_sphere_pdf()); }});
  w.push_back({"cosine hemisphere", square_to_cosine_hemisphere, cosine_hemisphere_to_square,
               [](Vec3 v) { return double(cosine_hemisphere_pdf(v)); }});
  for (float omc : {1e-6f, 2.0f / 11.0f, 1.0f, 16.0f / 11.0f}) {
    w.push_back({"cone 1-cos " + std::to_string(omc), [=](Vec2 u) { return square_to_uniform_cone(u, omc); },
                 [=](Vec3 v) { return uniform_cone_to_square(v, omc); },
                 [=](Vec3 v) { return one_minus_cos_theta(v) <= omc ? double(uniform_cone_pdf(omc)) : 0.0; }, omc,
                 omc > 1e-3f});
  }
  for (float n : {1.0f, 10.0f, 100.0f, 1e5f}) {
    w.push_back({"power cosine " + std::to_string(n), [=](Vec2 u) { return square_to_power_cosine(u, n); },
                 [=](Vec3 v) { return power_cosine_to_square(v, n); },
                 [=](Vec3 v) { return double(power_cosine_pdf(v, n)); }, 2.0, n <= 10.0f});
  }
  return w;
}

// The unit direction with 1 - cos(theta) = x about +z at azimuth phi, built
// so that tiny x keep their precision.
Vec3 direction_from_omc(double x, double phi) {
  const double s = std::sqrt(std::max(0.0, x * (2.0 - x)));
  return {float(s * std::cos(phi)), float(s * std::sin(phi)), float(1.0 - x)};
}

// Sample then invert (u comes back) and invert then sample (the direction
// comes back) on a grid; the first failure of each warp is reported.
void expect_round_trip(const DirectionWarp& w) {
  for (int i = 1; i < 20; ++i) {
    for (int j = 1; j < 20; ++j) {
      const Vec2 u(i / 20.0f, j / 20.0f);
      const Vec3 d = w.sample(u);
      ASSERT_NEAR(glm::length(d), 1.0f, 1e-5f) << w.name;
      ASSERT_GT(w.pdf(d), 0.0) << w.name << " sampled a direction outside its support";
      const Vec2 back = w.inverse(d);
      ASSERT_NEAR(back.x, u.x, 2e-4f) << w.name << " at " << u.x << ", " << u.y;
      ASSERT_NEAR(back.y, u.y, 1e-5f) << w.name << " at " << u.x << ", " << u.y;
      const Vec3 again = w.sample(w.inverse(d));
      ASSERT_NEAR(glm::dot(again, d), 1.0f, 1e-5f) << w.name;
    }
  }
}

TEST(Sampling, DirectionWarpsRoundTrip) {
  for (const DirectionWarp& w : direction_warps()) expect_round_trip(w);
}

TEST(Sampling, DirectionPdfsIntegrateToOne) {
  // Every density here is symmetric about +z: int pdf dw = 2 pi int pdf dx
  // over x = 1 - cos in [0, 2], by the midpoint rule in log x from 1e-12
  // (so that the smallest cone has thousands of nodes), at several azimuths.
  const int n = 200000;
  const double lo = std::log(1e-12), hi = std::log(2.0);
  for (const DirectionWarp& w : direction_warps()) {
    for (double phi : {0.3, 2.0, 4.5}) {
      double sum = 0.0;
      for (int i = 0; i < n; ++i) {
        const double x = std::exp(lo + (hi - lo) * (i + 0.5) / n);
        sum += w.pdf(direction_from_omc(x, phi)) * x;
      }
      EXPECT_NEAR(2.0 * M_PI * sum * (hi - lo) / n, 1.0, 2e-4) << w.name << " at phi " << phi;
    }
  }
}

TEST(Sampling, DirectionWarpsMatchTheirPdfsChi2) {
  // Supports that end inside the sphere (hemisphere, cones) are first
  // spread over the whole sphere by z' = 1 - 2 (1 - z) / (1 - cos theta_max)
  // (a constant Jacobian), so that no cell edge cuts a jump of the density;
  // samples outside the support fail. The sharpest lobes and the tiniest
  // cone fit in one cell and are left to the round trips.
  std::vector<DirectionWarp> cases;
  for (const DirectionWarp& w : direction_warps())
    if (w.chi2) cases.push_back(w);
  // The concentric disk, lifted onto the hemisphere by Malley's method: a
  // uniform disk becomes the cosine-weighted hemisphere.
  cases.push_back({"concentric disk (lifted)",
                   [](Vec2 u) {
                     const Vec2 d = square_to_concentric_disk(u);
                     return Vec3(d.x, d.y, safe_sqrt(1.0f - d.x * d.x - d.y * d.y));
                   },
                   nullptr, [](Vec3 v) { return double(cosine_hemisphere_pdf(v)); }});
  ASSERT_EQ(cases.size(), 9u);
  Chi2Options o;
  o.tests = int(cases.size());
  o.sub = 16;
  for (const DirectionWarp& c : cases) {
    const double k = c.support_omc;
    const auto spread = [k](Vec3 v) -> std::optional<Vec3> {
      const double x = one_minus_cos_theta(v);
      if (x > k * (1.0 + 1e-6)) return std::nullopt;
      const double phi = std::atan2(v.y, v.x);
      return direction_from_omc(std::min(2.0, 2.0 * x / k), phi);
    };
    const Chi2Result r = test::chi2_test(
        [&](Vec2 u, float) { return k == 2.0 ? std::optional<Vec3>(c.sample(u)) : spread(c.sample(u)); },
        [&](Vec3 v) {
          if (k == 2.0) return c.pdf(v);
          const double x = one_minus_cos_theta(v) * k / 2.0;
          return c.pdf(direction_from_omc(x, std::atan2(v.y, v.x))) * k / 2.0;
        },
        o);
    EXPECT_TRUE(r.passed) << c.name << ": " << r.report;
  }
}

TEST(Sampling, OneMinusCosAndPowersKeepTheirPrecision) {
  for (double x : {1e-12, 1e-8, 1e-5, 0.01, 0.5, 1.0, 1.5, 2.0}) {
    const Vec3 w = direction_from_omc(x, 0.7);
    // The float direction's own 1 - cos, in double.
    const double z = double(w.z), s2 = double(w.x) * w.x + double(w.y) * w.y;
    const double exact = z > 0.0 ? s2 / (1.0 + z) : 1.0 - z;
    EXPECT_NEAR(one_minus_cos_theta(w), exact, 1e-6 * exact) << x;
  }
  for (double x : {0.0, 1e-9, 1e-7, 1e-4, 0.1, 0.9}) {
    for (double n : {0.0, 1.0, 20.0, 1e3, 1e5}) {
      const double exact = std::pow(1.0 - double(float(x)), n);  // of the float argument
      EXPECT_NEAR(pow_one_minus(float(x), float(n)), exact, 2e-6 * exact + 1e-30) << x << " ^ " << n;
    }
  }
  EXPECT_EQ(pow_one_minus(1.0f, 3.0f), 0.0f);
  EXPECT_EQ(pow_one_minus(1.5f, 3.0f), 0.0f);
}

// The area of the cell [x0, x1] x [y0, y1] below the diagonal x + y <= 1,
// by the midpoint rule on a continuous piecewise-linear integrand.
double area_below_diagonal(double x0, double x1, double y0, double y1) {
  const int n = 256;
  double sum = 0.0;
  for (int i = 0; i < n; ++i) {
    const double x = x0 + (x1 - x0) * (i + 0.5) / n;
    sum += std::clamp(1.0 - x - y0, 0.0, y1 - y0);
  }
  return sum * (x1 - x0) / n;
}

TEST(Sampling, UniformTriangleRoundTripAndChi2) {
  for (int i = 1; i < 20; ++i) {
    for (int j = 1; j < 20; ++j) {
      const Vec2 u(i / 20.0f, j / 20.0f);
      const Vec2 b = square_to_uniform_triangle(u);
      ASSERT_GE(b.x, 0.0f);
      ASSERT_GE(b.y, 0.0f);
      ASSERT_LE(b.x + b.y, 1.0f + 1e-6f);
      const Vec2 back = uniform_triangle_to_square(b);
      ASSERT_NEAR(back.x, u.x, 1e-5f);
      ASSERT_NEAR(back.y, u.y, 1e-5f);
    }
  }
  // (b1, b2) uniform over the triangle: density 2, a 12 x 12 grid over the
  // unit square, the diagonal's cells weighed by their exact area.
  const int g = 12, n = 200000;
  std::vector<double> observed(g * g, 0.0), expected(g * g, 0.0);
  for (int i = 0; i < n; ++i) {
    const Vec2 b = square_to_uniform_triangle(hashed_square(uint64_t(i), 21));
    observed[std::min(int(b.y * g), g - 1) * g + std::min(int(b.x * g), g - 1)] += 1.0;
  }
  for (int y = 0; y < g; ++y)
    for (int x = 0; x < g; ++x)
      expected[y * g + x] = 2.0 * n * area_below_diagonal(double(x) / g, double(x + 1) / g, double(y) / g, double(y + 1) / g);
  const Chi2Result r = test::chi2_from_counts(observed, expected, n);
  EXPECT_TRUE(r.passed) << r.report;
}

// The x in [0, 1) whose cumulative weight (in double, from the weights
// themselves) is u: the inverse the class should compute.
double cdf_of(const std::vector<float>& w, double x) {
  const int n = int(w.size());
  const double total = std::accumulate(w.begin(), w.end(), 0.0);
  const int bin = std::min(int(x * n), n - 1);
  double below = 0.0;
  for (int i = 0; i < bin; ++i) below += w[i];
  return (below + w[bin] * (x * n - bin)) / total;
}

const std::vector<float> kWeights = {0.0f, 1.0f, 3.0f, 0.0f, 0.0f, 2.0f, 5.0f, 0.5f, 0.0f};

TEST(Distribution1D, SampleInvertsTheCdfOfItsWeights) {
  const Distribution1D d(kWeights);
  const int n = int(kWeights.size());
  const double mean = std::accumulate(kWeights.begin(), kWeights.end(), 0.0) / n;
  for (int k = 0; k <= 2000; ++k) {
    const float u = std::min(k / 2000.0f, kOneMinusEpsilon);
    float pdf = 0.0f;
    int bin = -1;
    const float x = d.sample_continuous(u, &pdf, &bin);
    ASSERT_GE(x, 0.0f);
    ASSERT_LT(x, 1.0f);
    ASSERT_EQ(bin, std::min(int(x * n), n - 1)) << u;
    ASSERT_GT(kWeights[bin], 0.0f) << "u " << u << " landed in an empty bin";
    ASSERT_NEAR(cdf_of(kWeights, x), u, 2e-6) << u;
    ASSERT_NEAR(pdf, kWeights[bin] / mean, 1e-5 * pdf) << u;
    ASSERT_NEAR(pdf, d.pdf_continuous(x), 1e-6 * pdf) << u;
    // Discrete: the same bin, and u rescaled within it.
    float prob = 0.0f, remapped = -1.0f;
    ASSERT_EQ(d.sample_discrete(u, &prob, &remapped), bin) << u;
    ASSERT_NEAR(prob, kWeights[bin] / (mean * n), 1e-6) << u;
    ASSERT_NEAR(remapped, x * n - bin, 1e-4) << u;
  }
}

TEST(Distribution1D, PdfIntegratesToOneAndMatchesWeights) {
  const Distribution1D d(kWeights);
  const int n = int(kWeights.size());
  const double total = std::accumulate(kWeights.begin(), kWeights.end(), 0.0);
  EXPECT_EQ(d.size(), n);
  EXPECT_NEAR(d.integral(), total / n, 1e-12);
  double integral = 0.0, probability = 0.0;
  for (int i = 0; i < 4 * n; ++i) integral += d.pdf_continuous((i + 0.5f) / (4 * n)) / (4 * n);
  for (int i = 0; i < n; ++i) {
    EXPECT_NEAR(d.probability(i), kWeights[i] / total, 1e-7) << i;
    probability += d.probability(i);
  }
  EXPECT_NEAR(integral, 1.0, 1e-6);
  EXPECT_NEAR(probability, 1.0, 1e-6);
  // All zero: uniform, with integral 0.
  const std::vector<float> zeros(5, 0.0f);
  const Distribution1D z(zeros);
  EXPECT_EQ(z.integral(), 0.0);
  for (int i = 0; i < 5; ++i) EXPECT_FLOAT_EQ(z.probability(i), 0.2f);
  EXPECT_FLOAT_EQ(z.pdf_continuous(0.3f), 1.0f);
  float pdf = 0.0f;
  EXPECT_NEAR(z.sample_continuous(0.37f, &pdf, nullptr), 0.37f, 1e-6f);
  EXPECT_FLOAT_EQ(pdf, 1.0f);
}

TEST(Distribution1D, SamplesFollowThePdfChi2) {
  // Three cells per bin (so uniformity within a bin counts too), and the
  // discrete sampler's remapped u, which must be uniform on [0, 1).
  const Distribution1D d(kWeights);
  const int n = int(kWeights.size()), cells = 3 * n, count = 100000, r_cells = 10;
  const double total = std::accumulate(kWeights.begin(), kWeights.end(), 0.0);
  std::vector<double> observed(cells, 0.0), expected(cells, 0.0), bins(n, 0.0), bin_expected(n, 0.0),
      remapped(r_cells, 0.0), remapped_expected(r_cells, count / double(r_cells));
  for (int i = 0; i < count; ++i) {
    const float u = hashed_square(uint64_t(i), 31).x;
    observed[std::min(int(d.sample_continuous(u, nullptr, nullptr) * cells), cells - 1)] += 1.0;
    float r = 0.0f;
    bins[d.sample_discrete(u, nullptr, &r)] += 1.0;
    remapped[std::min(int(r * r_cells), r_cells - 1)] += 1.0;
  }
  for (int c = 0; c < cells; ++c) expected[c] = count * kWeights[c / 3] / total / 3.0;
  for (int b = 0; b < n; ++b) bin_expected[b] = count * kWeights[b] / total;
  const Chi2Result a = test::chi2_from_counts(observed, expected, count, 0.01, 3);
  const Chi2Result b = test::chi2_from_counts(bins, bin_expected, count, 0.01, 3);
  const Chi2Result c = test::chi2_from_counts(remapped, remapped_expected, count, 0.01, 3);
  EXPECT_TRUE(a.passed) << "continuous: " << a.report;
  EXPECT_TRUE(b.passed) << "discrete: " << b.report;
  EXPECT_TRUE(c.passed) << "remapped: " << c.report;
}

// A 5 x 3 grid (row 0 at v = 0) with an empty row and empty cells.
const int kW = 5, kH = 3;
const std::vector<float> kGrid = {1.0f, 0.0f, 2.0f, 4.0f, 0.5f,  //
                                  0.0f, 0.0f, 0.0f, 0.0f, 0.0f,  //
                                  3.0f, 1.0f, 0.0f, 0.0f, 6.0f};

TEST(Distribution2D, SampleInvertsTheCdfsOfItsWeights) {
  const Distribution2D d(kGrid, kW, kH);
  const double mean = std::accumulate(kGrid.begin(), kGrid.end(), 0.0) / (kW * kH);
  std::vector<float> rows(kH, 0.0f);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) rows[y] += kGrid[y * kW + x];
  for (int i = 0; i <= 40; ++i) {
    for (int j = 0; j <= 40; ++j) {
      const Vec2 u(std::min(i / 40.0f, kOneMinusEpsilon), std::min(j / 40.0f, kOneMinusEpsilon));
      float pdf = 0.0f;
      const Vec2 p = d.sample(u, &pdf);
      ASSERT_TRUE(p.x >= 0.0f && p.x < 1.0f && p.y >= 0.0f && p.y < 1.0f);
      const int cx = std::min(int(p.x * kW), kW - 1), cy = std::min(int(p.y * kH), kH - 1);
      const float w = kGrid[cy * kW + cx];
      ASSERT_GT(w, 0.0f) << "landed in an empty cell at " << u.x << ", " << u.y;
      // v inverts the marginal over rows, x the conditional within the row.
      ASSERT_NEAR(cdf_of(rows, p.y), u.y, 2e-6);
      const std::vector<float> row(kGrid.begin() + cy * kW, kGrid.begin() + (cy + 1) * kW);
      ASSERT_NEAR(cdf_of(row, p.x), u.x, 2e-6);
      ASSERT_NEAR(pdf, w / mean, 1e-5 * pdf);
      ASSERT_NEAR(d.pdf(p), pdf, 1e-6 * pdf);
    }
  }
}

TEST(Distribution2D, PdfIntegratesToOneAndSamplesFollowItChi2) {
  const Distribution2D d(kGrid, kW, kH);
  const double total = std::accumulate(kGrid.begin(), kGrid.end(), 0.0);
  EXPECT_NEAR(d.integral(), total / (kW * kH), 1e-6);
  // Two cells per grid cell on each side.
  const int gw = 2 * kW, gh = 2 * kH, count = 100000;
  double integral = 0.0;
  std::vector<double> observed(gw * gh, 0.0), expected(gw * gh, 0.0);
  for (int y = 0; y < gh; ++y) {
    for (int x = 0; x < gw; ++x) {
      integral += d.pdf(Vec2((x + 0.5f) / gw, (y + 0.5f) / gh)) / (gw * gh);
      expected[y * gw + x] = count * kGrid[(y / 2) * kW + x / 2] / total / 4.0;
    }
  }
  EXPECT_NEAR(integral, 1.0, 1e-6);
  for (int i = 0; i < count; ++i) {
    const Vec2 p = d.sample(hashed_square(uint64_t(i), 41), nullptr);
    observed[std::min(int(p.y * gh), gh - 1) * gw + std::min(int(p.x * gw), gw - 1)] += 1.0;
  }
  const Chi2Result r = test::chi2_from_counts(observed, expected, count);
  EXPECT_TRUE(r.passed) << r.report;
}

TEST(Sampling, PowerHeuristic) {
  EXPECT_FLOAT_EQ(power_heuristic(1.0f, 3.0f, 1.0f, 1.0f), 0.9f);
  EXPECT_FLOAT_EQ(power_heuristic(1.0f, 1.0f, 1.0f, 3.0f), 0.1f);
  EXPECT_FLOAT_EQ(power_heuristic(2.0f, 1.0f, 1.0f, 1.0f), 0.8f);
  EXPECT_FLOAT_EQ(power_heuristic(1.0f, 2.0f, 1.0f, 2.0f) + power_heuristic(1.0f, 2.0f, 1.0f, 2.0f), 1.0f);
  EXPECT_EQ(power_heuristic(1.0f, 0.0f, 1.0f, 0.0f), 0.0f);
  EXPECT_EQ(power_heuristic(1.0f, 1e30f, 1.0f, 1.0f), 1.0f);  // f^2 overflows: all weight to f
  EXPECT_EQ(power_heuristic(1.0f, 0.0f, 1.0f, 5.0f), 0.0f);
}

}  // namespace
}  // namespace radiant
