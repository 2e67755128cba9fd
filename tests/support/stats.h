// Statistical helpers for the tests: the chi-square goodness-of-fit test of a
// direction sampler against its own density, and one-sample t-tests of Monte
// Carlo estimates against closed forms.
#pragma once

#include <radiant/math.h>

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace radiant::test {

// Regularised lower incomplete gamma P(a, x) and the chi-square survival
// function Q(dof, x) = 1 - P(dof/2, x/2).
double regularized_gamma_p(double a, double x);
double chi2_survival(double statistic, double dof);
// Two-sided p-value of Student's t with nu degrees of freedom.
double student_t_two_sided_p(double t, double nu);

struct Chi2Result {
  bool passed = false;
  double statistic = 0.0, dof = 0.0, p_value = 0.0, significance = 0.0;
  std::string report;  // the table of observed and expected counts, for failures
};

// The chi-square statistic of observed against expected counts per cell
// (expected counts sum to sample_count): cells expected to hold fewer than 5
// samples are pooled; a cell expected to hold none fails the test outright
// if it holds more than 1e-5 of the samples. Sidak-corrected as below.
Chi2Result chi2_from_counts(const std::vector<double>& observed, const std::vector<double>& expected, int sample_count,
                            double alpha = 0.01, int tests = 1);

// Samples directions over the whole sphere (world or local frame: the
// sampler and the pdf must agree) and compares their histogram on an odd
// theta x phi grid with the counts the pdf predicts. The density is
// integrated over each cell numerically (Simpson's rule in cos(theta) and
// phi, `sub` points per cell side); cells expected to hold fewer than 5
// samples are pooled; failed samples (nullopt) are a cell of their own, whose
// expectation is 1 - integral of pdf. `tests` is the number of chi-square
// tests the calling test runs: the significance level alpha is Sidak-
// corrected to 1 - (1 - alpha)^(1/tests).
struct Chi2Options {
  int theta_bins = 11;  // odd, so no cell edge lies on an axis of symmetry
  int phi_bins = 21;
  int sample_count = 200000;
  int sub = 8;
  double alpha = 0.01;
  int tests = 1;
  uint64_t seed = 7;
};
Chi2Result chi2_test(const std::function<std::optional<Vec3>(Vec2 u, float u_extra)>& sample,
                     const std::function<double(Vec3 w)>& pdf, const Chi2Options& options = {});

// Mean and standard error of a set of Monte Carlo samples.
struct Estimate {
  double mean = 0.0, stderr_ = 0.0;
  size_t n = 0;
};
Estimate estimate_of(const std::function<double(size_t i)>& sample, size_t n);

// One-sample t-test: passes when the estimate is consistent with `reference`
// at significance alpha (two-sided). A zero standard error must match
// exactly (to float precision, relative 1e-5).
struct TTestResult {
  bool passed = false;
  double t = 0.0, p_value = 0.0;
  std::string report;
};
TTestResult t_test(const Estimate& e, double reference, double alpha = 1e-3);

}  // namespace radiant::test
