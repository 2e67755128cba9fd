// The statistics helpers themselves: known values, and tests that must fail.
#include "support/stats.h"

#include <radiant/hash.h>
#include <radiant/sampling.h>

#include <gtest/gtest.h>

namespace radiant::test {
namespace {

TEST(Stats, Chi2SurvivalKnownValues) {
  // Q(dof 2, x) = exp(-x/2); Q(1, 3.841459) = 0.05.
  EXPECT_NEAR(chi2_survival(3.0, 2.0), std::exp(-1.5), 1e-10);
  EXPECT_NEAR(chi2_survival(3.841459, 1.0), 0.05, 1e-6);
  EXPECT_NEAR(chi2_survival(124.342, 100.0), 0.05, 1e-4);
}

TEST(Stats, StudentTKnownValues) {
  // t = 2.228 at nu = 10 is the two-sided 5% point.
  EXPECT_NEAR(student_t_two_sided_p(2.228139, 10.0), 0.05, 1e-5);
  EXPECT_NEAR(student_t_two_sided_p(0.0, 5.0), 1.0, 1e-12);
}

TEST(Stats, Chi2AcceptsCorrectSamplerAndRejectsWrongPdf) {
  const auto sample = [](Vec2 u, float) -> std::optional<Vec3> { return square_to_cosine_hemisphere(u); };
  const auto right = [](Vec3 w) { return double(cosine_hemisphere_pdf(w)); };
  const auto wrong = [](Vec3 w) { return double(uniform_hemisphere_pdf(w)); };
  const Chi2Result ok = chi2_test(sample, right);
  EXPECT_TRUE(ok.passed) << ok.report;
  const Chi2Result bad = chi2_test(sample, wrong);
  EXPECT_FALSE(bad.passed) << bad.report;
}

TEST(Stats, TTestRejectsBiasedEstimate) {
  const auto unit = [](size_t i) { return double(bits_to_unit_float(uint32_t(hash_values(i, 3u)))); };
  const Estimate e = estimate_of(unit, 100000);
  EXPECT_TRUE(t_test(e, 0.5).passed) << t_test(e, 0.5).report;
  EXPECT_FALSE(t_test(e, 0.51).passed) << t_test(e, 0.51).report;
}

}  // namespace
}  // namespace radiant::test
