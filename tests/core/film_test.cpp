// The film's standard error (film.h, docs/estimators.md): per sample with
// one replicate; with R replicates the spread of the replicate means,
// weighted by their shares when the counts differ; unknown below 2 samples.
// Each expectation is computed here from the samples themselves, not from
// the film's sums.
#include <radiant/film.h>
#include <radiant/sampler.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace radiant::test {
namespace {

std::vector<double> values(int n) {
  std::vector<double> v;
  for (int i = 0; i < n; ++i) v.push_back(0.3 + 0.7 * std::sin(1.7 * i + 0.4) * std::sin(1.7 * i + 0.4) + 0.01 * i);
  return v;
}

Film film_with(int replicates, const std::vector<double>& v) {
  Film film(2, 1, {}, replicates);
  for (double x : v) film.add_sample(1, Rgb(float(x), float(2 * x), 0.0f));
  return film;
}

// The randomised-QMC estimate from the samples, replicate r holding samples
// r, r + R, ...: k / (k - 1) * sum_r (c_r / n)^2 (m_r - m)^2.
double expected_stderr(const std::vector<double>& v, int R) {
  const int n = int(v.size());
  double m = 0.0;
  for (double x : v) m += double(float(x));
  m /= n;
  const int k = std::min(n, R);
  double s = 0.0;
  for (int r = 0; r < k; ++r) {
    double sum = 0.0;
    int c = 0;
    for (int i = r; i < n; i += R) sum += double(float(v[i])), ++c;
    const double w = double(c) / n, d = sum / c - m;
    s += w * w * d * d;
  }
  return std::sqrt(s * k / (k - 1));
}

TEST(FilmStderr, EqualReplicatesGiveTheSpreadOfTheirMeansOverSqrtR) {
  const std::vector<double> v = values(24);  // 8 replicates of 3
  const Film film = film_with(8, v);
  // The sample standard deviation of the 8 replicate means over sqrt(8).
  double means[8], mm = 0.0;
  for (int r = 0; r < 8; ++r) {
    means[r] = (double(float(v[r])) + double(float(v[r + 8])) + double(float(v[r + 16]))) / 3.0;
    mm += means[r] / 8.0;
  }
  double ss = 0.0;
  for (double m : means) ss += (m - mm) * (m - mm);
  const double expected = std::sqrt(ss / 7.0) / std::sqrt(8.0);
  EXPECT_NEAR(film.standard_error(1).x, expected, 1e-12);
  EXPECT_NEAR(film.standard_error(1).y, 2.0 * expected, 1e-12);
  EXPECT_EQ(film.standard_error(1).z, 0.0);
}

TEST(FilmStderr, UnequalReplicatesAreWeightedByTheirShares) {
  for (int n : {2, 3, 5, 11, 13, 30}) {
    const std::vector<double> v = values(n);
    const Film film = film_with(4, v);
    EXPECT_NEAR(film.standard_error(1).x, expected_stderr(v, 4), 1e-12) << n;
  }
}

TEST(FilmStderr, OneReplicateIsThePerSampleEstimate) {
  const std::vector<double> v = values(10);
  const Film film = film_with(1, v);
  double m = 0.0, ss = 0.0;
  for (double x : v) m += double(float(x)) / 10.0;
  for (double x : v) ss += (double(float(x)) - m) * (double(float(x)) - m);
  EXPECT_NEAR(film.standard_error(1).x, std::sqrt(ss / 9.0 / 10.0), 1e-12);
}

TEST(FilmStderr, FewerThanTwoSamplesHaveAnUnknownErrorNeverZero) {
  for (int R : {1, 8}) {
    Film film = film_with(R, {0.5});
    EXPECT_FALSE(film.error_known(1));
    EXPECT_FALSE(film.error_known(0));  // no sample at all
    EXPECT_TRUE(std::isinf(film.standard_error(1).x));
    EXPECT_TRUE(std::isinf(film.relative_error(1)));
    EXPECT_TRUE(std::isinf(film.mean_relative_error()));
    const Image im = film.to_image(false);
    (void)im;
    Film with_stderr(1, 1, {"stderr"}, R);
    with_stderr.add_sample(0, Rgb(0.5f));
    const Image one = with_stderr.to_image(false);
    EXPECT_EQ(one.at(one.channel("stderr.G"), 0, 0), -1.0f);
    with_stderr.add_sample(0, Rgb(0.7f));
    EXPECT_TRUE(with_stderr.error_known(0));
    EXPECT_NEAR(with_stderr.mean_relative_error(), 0.1 / 0.6, 1e-6) << R;
  }
}

}  // namespace
}  // namespace radiant::test

namespace radiant::test {
namespace {

// sample_range: the fewest and most samples of the held pixels and their
// total in one sweep, as min_samples, max_samples and total_samples give
// them; 0, 0 and 0 for none held.
TEST(FilmSampleRange, HeldPixelsOnly) {
  Film film(3, 2, {});
  const uint32_t counts[6] = {4, 9, 2, 7, 30, 5};
  for (size_t i = 0; i < 6; ++i) film.pixel(i).radiance.n = counts[i];
  EXPECT_EQ(film.sample_range().min, 2u);
  EXPECT_EQ(film.sample_range().max, 30u);
  EXPECT_EQ(film.sample_range().total, 57u);
  // Pixels 2 (the fewest) and 4 (the most) not held.
  film.hold_only({1, 1, 0, 1, 0, 1});
  EXPECT_EQ(film.sample_range().min, 4u);
  EXPECT_EQ(film.sample_range().max, 9u);
  EXPECT_EQ(film.sample_range().total, 25u);
  EXPECT_EQ(film.sample_range().total, film.total_samples());
  EXPECT_EQ(film.min_samples(), 4u);
  EXPECT_EQ(film.max_samples(), 9u);
  film.hold_only(std::vector<uint8_t>(6, 0));
  EXPECT_EQ(film.sample_range().min, 0u);
  EXPECT_EQ(film.sample_range().max, 0u);
  EXPECT_EQ(film.sample_range().total, 0u);
}

}  // namespace
}  // namespace radiant::test
