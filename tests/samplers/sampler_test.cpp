// The samplers: determinism per (pixel, sample, dimension, seed), uniformity,
// stratification, the (0,2)-net property of scrambled Sobol points and the
// convergence rate they buy on a smooth integrand.
#include <radiant/hash.h>
#include <radiant/sampler.h>

#include <gtest/gtest.h>

#include "samplers/sobol.h"
#include "samplers/stratified.h"
#include "support/stats.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

namespace radiant {
namespace {

const SamplerType kAllTypes[] = {SamplerType::Independent, SamplerType::Stratified, SamplerType::Sobol};

// Pearson's chi-square of points against the uniform density on a g x g grid
// of the unit square; returns the p-value.
double uniform_grid_p_value(const std::vector<Vec2>& points, int g) {
  std::vector<double> counts(size_t(g) * g, 0.0);
  for (Vec2 p : points) {
    EXPECT_GE(p.x, 0.0f);
    EXPECT_LT(p.x, 1.0f);
    EXPECT_GE(p.y, 0.0f);
    EXPECT_LT(p.y, 1.0f);
    const int ix = std::clamp(int(p.x * g), 0, g - 1), iy = std::clamp(int(p.y * g), 0, g - 1);
    counts[size_t(iy) * g + ix] += 1.0;
  }
  const double expected = double(points.size()) / (g * g);
  double stat = 0.0;
  for (double c : counts) stat += (c - expected) * (c - expected) / expected;
  return test::chi2_survival(stat, g * g - 1);
}

// Sidak-corrected significance for `tests` tests at overall alpha.
double sidak(double alpha, int tests) { return 1.0 - std::pow(1.0 - alpha, 1.0 / tests); }

TEST(Samplers, ValuesDependOnlyOnPixelIndexDimensionAndSeed) {
  struct Query {
    Pixel pixel;
    uint32_t index, dimension;
  };
  for (SamplerType type : kAllTypes)
  for (int replicates : {1, 5}) {
    const int spp = 12;
    std::vector<Query> queries;
    for (int y = 0; y < 3; ++y)
      for (int x = 0; x < 4; ++x)
        for (uint32_t i = 0; i < uint32_t(spp); ++i)
          for (uint32_t d = 0; d < 7; ++d) queries.push_back({Pixel(x, y), i, d});
    // Values in order: a get_2d at dimension d, then a get_1d at d + 2.
    const auto values = [&](Sampler& s, const Query& q) {
      s.start_pixel_sample(q.pixel, q.index, q.dimension);
      const Vec2 a = s.get_2d();
      const float b = s.get_1d();
      return Vec3(a, b);
    };
    auto s1 = make_sampler(type, spp, 5, replicates);
    std::vector<Vec3> in_order;
    for (const Query& q : queries) in_order.push_back(values(*s1, q));
    // A shuffled order through a clone of a used sampler gives the same values.
    std::vector<size_t> perm(queries.size());
    std::iota(perm.begin(), perm.end(), size_t(0));
    for (size_t i = perm.size() - 1; i > 0; --i) std::swap(perm[i], perm[hash_values(i, 77u) % (i + 1)]);
    auto s2 = s1->clone();
    for (size_t k : perm) {
      const Vec3 v = values(*s2, queries[k]);
      ASSERT_EQ(v, in_order[k]) << to_string(type) << " query " << k;
    }
    // Resuming at a dimension equals consuming the dimensions before it.
    auto s3 = make_sampler(type, spp, 5, replicates);
    s3->start_pixel_sample(Pixel(2, 1), 3, 0);
    s3->get_2d();
    s3->get_1d();
    const Vec2 third = s3->get_2d();
    s3->start_pixel_sample(Pixel(2, 1), 3, 3);
    EXPECT_EQ(s3->get_2d(), third) << to_string(type);
    // Another seed gives other values.
    auto s4 = make_sampler(type, spp, 6, replicates);
    EXPECT_NE(values(*s4, queries[5]), in_order[5]) << to_string(type);
  }
}

TEST(Samplers, PointsAreUniformOverManyPixels) {
  // Every sampler, several spp (a square, a non-square, a prime, a power of
  // two), 2D requests at two dimensions, the x coordinates of two different
  // requests paired (decorrelation of dimensions) and 1D requests.
  // With 1 and with 8 replicates (spp 12 and 7: replicates of unequal counts).
  const int spps[] = {16, 12, 7, 64};
  const int tests = 3 * 4 * 4 * 2;
  const double alpha = sidak(0.01, tests);
  for (SamplerType type : kAllTypes)
  for (int replicates : {1, 8}) {
    for (int spp : spps) {
      auto s = make_sampler(type, spp, 11, replicates);
      std::vector<Vec2> at2, at6, cross, one_d;
      for (int px = 0; px < 64 * 64 * 16 / spp; ++px) {
        const Pixel pixel(px % 97, px / 97);
        for (int i = 0; i < spp; ++i) {
          s->start_pixel_sample(pixel, i, 2);
          const Vec2 a = s->get_2d();
          s->start_pixel_sample(pixel, i, 6);
          const Vec2 b = s->get_2d();
          s->start_pixel_sample(pixel, i, 9);
          const float c = s->get_1d(), d = s->get_1d();
          at2.push_back(a);
          at6.push_back(b);
          cross.push_back({a.x, b.x});
          one_d.push_back({c, d});
        }
      }
      for (const auto* pts : {&at2, &at6, &cross, &one_d}) {
        const double p = uniform_grid_p_value(*pts, 13);
        EXPECT_GT(p, alpha) << to_string(type) << " spp " << spp << " R " << replicates << " set " << (pts - &at2);
      }
    }
  }
}

TEST(Samplers, UniformityTestRejectsASkewedSampler) {
  // The same check on independent points warped slightly towards 0.
  auto s = make_sampler(SamplerType::Independent, 16, 11);
  std::vector<Vec2> pts;
  for (int px = 0; px < 4096; ++px)
    for (int i = 0; i < 16; ++i) {
      s->start_pixel_sample(Pixel(px, 0), i, 2);
      const Vec2 u = s->get_2d();
      pts.push_back({std::pow(u.x, 1.05f), u.y});
    }
  EXPECT_LT(uniform_grid_p_value(pts, 13), 1e-4);
}

TEST(Samplers, PermuteIndexIsABijection) {
  for (uint32_t n : {1u, 2u, 3u, 7u, 12u, 16u, 33u, 1000u}) {
    for (uint64_t key : {0ull, 1ull, 0x1234567890abcdefull}) {
      std::vector<int> seen(n, 0);
      for (uint32_t i = 0; i < n; ++i) {
        const uint32_t j = permute_index(i, n, key);
        ASSERT_LT(j, n);
        ++seen[j];
      }
      for (uint32_t j = 0; j < n; ++j) EXPECT_EQ(seen[j], 1) << "n " << n;
    }
  }
  // Different keys give different orders.
  int differ = 0;
  for (uint32_t i = 0; i < 16; ++i) differ += permute_index(i, 16, 1) != permute_index(i, 16, 2);
  EXPECT_GT(differ, 4);
}

TEST(Samplers, StratifiedPutsOnePointInEveryStratum) {
  for (int spp : {1, 2, 7, 12, 16, 20, 64}) {
    int nx, ny;
    stratified_grid(spp, &nx, &ny);
    ASSERT_EQ(nx * ny, spp);
    ASSERT_LE(nx, ny);
    auto s = make_sampler(SamplerType::Stratified, spp, 3);
    for (int px = 0; px < 5; ++px) {
      for (uint32_t dim : {0u, 2u, 5u}) {
        std::vector<int> grid(spp, 0), line(spp, 0);
        for (int i = 0; i < spp; ++i) {
          s->start_pixel_sample(Pixel(px, 2 * px), i, dim);
          const Vec2 u = s->get_2d();
          ++grid[int(u.y * ny) * nx + int(u.x * nx)];
          const float v = s->get_1d();
          ++line[int(v * spp)];
        }
        for (int k = 0; k < spp; ++k) {
          EXPECT_EQ(grid[k], 1) << "spp " << spp << " stratum " << k;
          EXPECT_EQ(line[k], 1) << "spp " << spp << " 1D stratum " << k;
        }
      }
    }
  }
}

// Counts of 2^k points over the elementary intervals of shape
// 2^-a x 2^-(k-a); true when every interval holds exactly one.
bool one_per_elementary_interval(const std::vector<Vec2>& pts, int k, int a) {
  const int nx = 1 << a, ny = 1 << (k - a);
  std::vector<int> c(size_t(nx) * ny, 0);
  for (Vec2 p : pts) ++c[size_t(int(p.y * ny)) * nx + int(p.x * nx)];
  return std::all_of(c.begin(), c.end(), [](int v) { return v == 1; });
}

TEST(Samplers, SobolPowerOfTwoSamplesFormAScrambledNet) {
  for (int k : {2, 5, 8, 10}) {
    const int spp = 1 << k;
    auto s = make_sampler(SamplerType::Sobol, spp, 9);
    for (int px = 0; px < 4; ++px) {
      for (uint32_t dim : {0u, 2u, 3u, 8u}) {
        std::vector<Vec2> pts;
        std::vector<float> line;
        for (int i = 0; i < spp; ++i) {
          s->start_pixel_sample(Pixel(px, 7), i, dim);
          pts.push_back(s->get_2d());
          line.push_back(s->get_1d());
        }
        for (int a = 0; a <= k; ++a) EXPECT_TRUE(one_per_elementary_interval(pts, k, a)) << k << " " << a;
        std::vector<int> c(spp, 0);
        for (float v : line) ++c[int(v * spp)];
        EXPECT_TRUE(std::all_of(c.begin(), c.end(), [](int v) { return v == 1; })) << "1D, k " << k;
        // Prefixes of 2^j samples are nets too (a progressive sequence).
        std::vector<Vec2> half(pts.begin(), pts.begin() + spp / 2);
        for (int a = 0; a < k; ++a) EXPECT_TRUE(one_per_elementary_interval(half, k - 1, a));
      }
    }
  }
  // The check rejects points that are not a net: independent samples, and
  // an unshuffled but scrambled-per-sample sequence would not pass either.
  auto ind = make_sampler(SamplerType::Independent, 64, 9);
  std::vector<Vec2> pts;
  for (int i = 0; i < 64; ++i) {
    ind->start_pixel_sample(Pixel(0, 0), i, 2);
    pts.push_back(ind->get_2d());
  }
  bool all = true;
  for (int a = 0; a <= 6; ++a) all = all && one_per_elementary_interval(pts, 6, a);
  EXPECT_FALSE(all);
}

TEST(Samplers, SampleIndicesInterleaveTheReplicates) {
  // Sample n is sample n / R of replicate n % R; the first n samples give
  // replicate r replicate_samples(n, r, R) of them.
  for (uint32_t R : {1u, 3u, 8u})
    for (uint32_t n = 0; n < 40; ++n) {
      const ReplicateIndex ri = replicate_index(n, R);
      EXPECT_EQ(ri.replicate * 1 + ri.index * R, n);
      uint32_t total = 0;
      for (uint32_t r = 0; r < R; ++r) {
        uint32_t count = 0;
        for (uint32_t m = 0; m < n; ++m) count += replicate_index(m, R).replicate == r;
        EXPECT_EQ(replicate_samples(n, r, R), count) << n << " " << r << " " << R;
        total += count;
      }
      EXPECT_EQ(total, n);
    }
  EXPECT_EQ(effective_replicates(SamplerType::Independent, 8), 1);
  EXPECT_EQ(effective_replicates(SamplerType::Sobol, 8), 8);
  EXPECT_EQ(effective_replicates(SamplerType::Stratified, 4), 4);
}

TEST(Samplers, EveryStratifiedReplicateFillsItsOwnStrata) {
  // spp 100 with 8 replicates: replicates 0-3 have 13 strata, 4-7 have 12;
  // spp 5 with 8: replicates 0-4 have one sample (one stratum), 5-7 none.
  for (auto [spp, R] : {std::pair{100, 8}, std::pair{64, 8}, std::pair{20, 4}, std::pair{5, 8}}) {
    auto s = make_sampler(SamplerType::Stratified, spp, 3, R);
    for (int r = 0; r < std::min(spp, R); ++r) {
      const int n = int(replicate_samples(uint32_t(spp), uint32_t(r), uint32_t(R)));
      int nx, ny;
      stratified_grid(n, &nx, &ny);
      for (uint32_t dim : {0u, 2u, 5u}) {
        std::vector<int> grid(n, 0), line(n, 0);
        for (int j = 0; j < n; ++j) {
          s->start_pixel_sample(Pixel(4, 9), uint32_t(j * R + r), dim);
          const Vec2 u = s->get_2d();
          ++grid[int(u.y * ny) * nx + int(u.x * nx)];
          ++line[int(s->get_1d() * n)];
        }
        for (int k = 0; k < n; ++k) {
          EXPECT_EQ(grid[k], 1) << "spp " << spp << " replicate " << r << " stratum " << k;
          EXPECT_EQ(line[k], 1) << "spp " << spp << " replicate " << r << " 1D stratum " << k;
        }
      }
    }
  }
}

TEST(Samplers, EverySobolReplicateIsANetOfItsOwn) {
  const int R = 8, k = 5, per = 1 << k;
  auto s = make_sampler(SamplerType::Sobol, R * per, 9, R);
  for (int r = 0; r < R; ++r)
    for (uint32_t dim : {0u, 2u, 7u}) {
      std::vector<Vec2> pts;
      for (int j = 0; j < per; ++j) {
        s->start_pixel_sample(Pixel(3, 1), uint32_t(j * R + r), dim);
        pts.push_back(s->get_2d());
      }
      for (int a = 0; a <= k; ++a) EXPECT_TRUE(one_per_elementary_interval(pts, k, a)) << r << " " << a;
    }
}

TEST(Samplers, ReplicatesAreIndependentlyRandomised) {
  // Over many pixels, the same sample of two replicates forms a uniform
  // pair (x of replicate 0, x of replicate r): a shared scramble would put
  // the pairs on the diagonal. Also the first samples of the 8 replicates
  // of a pixel, pooled over pixels, are uniform.
  const int R = 8;
  const double alpha = sidak(0.01, 2 * 2 * 3);
  for (SamplerType type : {SamplerType::Stratified, SamplerType::Sobol}) {
    auto s = make_sampler(type, 64, 21, R);
    for (int r : {1, 5, 7}) {
      std::vector<Vec2> pairs, firsts;
      for (int px = 0; px < 8000; ++px) {
        const Pixel pixel(px % 101, px / 101);
        s->start_pixel_sample(pixel, 3 * R, 2);
        const Vec2 a = s->get_2d();
        s->start_pixel_sample(pixel, uint32_t(3 * R + r), 2);
        const Vec2 b = s->get_2d();
        pairs.push_back({a.x, b.x});
        firsts.push_back(b);
      }
      EXPECT_GT(uniform_grid_p_value(pairs, 13), alpha) << to_string(type) << " replicate " << r;
      EXPECT_GT(uniform_grid_p_value(firsts, 13), alpha) << to_string(type) << " replicate " << r;
    }
  }
}

TEST(Samplers, SobolDiffersBetweenPixelsAndDimensions) {
  auto s = make_sampler(SamplerType::Sobol, 16, 0);
  s->start_pixel_sample(Pixel(0, 0), 0, 2);
  const Vec2 a = s->get_2d(), b = s->get_2d();
  s->start_pixel_sample(Pixel(1, 0), 0, 2);
  const Vec2 c = s->get_2d();
  EXPECT_NE(a, b);
  EXPECT_NE(a, c);
}

// Least-squares slope of log(rms error) against log(N).
double fitted_slope(const std::vector<double>& n, const std::vector<double>& err) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double m = double(n.size());
  for (size_t i = 0; i < n.size(); ++i) {
    const double x = std::log(n[i]), y = std::log(err[i]);
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  return (m * sxy - sx * sy) / (m * sxx - sx * sx);
}

TEST(Samplers, SobolErrorFallsFasterThanIndependentOnASmoothIntegral) {
  // f(x, y) = exp(x) cos(y) + x y^2 over the unit square: (e - 1) sin 1 + 1/6.
  const double exact = (std::exp(1.0) - 1.0) * std::sin(1.0) + 1.0 / 6.0;
  const auto f = [](Vec2 u) { return std::exp(double(u.x)) * std::cos(double(u.y)) + double(u.x) * u.y * u.y; };
  const int replicas = 64;  // pixels, each an independent randomisation
  std::vector<double> ns;
  std::vector<double> err[3];
  for (int k = 2; k <= 10; k += 2) {
    const int spp = 1 << k;
    ns.push_back(spp);
    for (int t = 0; t < 3; ++t) {
      auto s = make_sampler(kAllTypes[t], spp, 1);
      double sq = 0.0;
      for (int r = 0; r < replicas; ++r) {
        double sum = 0.0;
        for (int i = 0; i < spp; ++i) {
          s->start_pixel_sample(Pixel(r, 3), i, 2);
          sum += f(s->get_2d());
        }
        sq += (sum / spp - exact) * (sum / spp - exact);
      }
      err[t].push_back(std::sqrt(sq / replicas));
    }
  }
  const double slope_ind = fitted_slope(ns, err[0]), slope_str = fitted_slope(ns, err[1]),
               slope_sob = fitted_slope(ns, err[2]);
  std::printf("rms error slopes: independent %.3f, stratified %.3f, sobol %.3f\n", slope_ind, slope_str, slope_sob);
  EXPECT_NEAR(slope_ind, -0.5, 0.15);  // N^-1/2
  EXPECT_LT(slope_str, -0.85);         // jittered, smooth 2D: N^-1
  EXPECT_LT(slope_sob, -1.2);          // scrambled (0,2)-net, smooth: N^-3/2
  EXPECT_LT(slope_sob, slope_ind - 0.6);
  EXPECT_LT(err[2].back(), err[0].back() / 10.0);
}

}  // namespace
}  // namespace radiant
