// Lambert: sampling against its pdf (including grazing views), reciprocity,
// albedo rho at every angle (quadrature and a white-furnace render).
#include "bsdfs/lambert.h"

#include "bsdf_check.h"

#include <gtest/gtest.h>

namespace radiant {
namespace {

using test::direction_deg;

TEST(Lambert, Chi2SamplingMatchesPdf) {
  const Lambert l(Rgb(0.7f, 0.5f, 0.2f));
  test::Chi2Options o;
  o.tests = 3;
  o.sub = 24;
  for (double a : {0.0, 60.0, 89.0}) {
    const auto r = test::chi2_bsdf(l, direction_deg(a, 10.0), o);
    EXPECT_TRUE(r.passed) << a << ": " << r.report;
  }
  for (double a : {0.0, 80.0, 89.0}) test::expect_sample_consistent(l, direction_deg(a), 5000);
}

TEST(Lambert, ReciprocalAndAlbedoIsRho) {
  const Lambert l(Rgb(0.8f));
  EXPECT_EQ(l.eval(direction_deg(10, 0), direction_deg(70, 180)), l.eval(direction_deg(70, 180), direction_deg(10, 0)));
  for (double a : {0.0, 45.0, 89.0}) {
    EXPECT_NEAR(test::directional_albedo(l, direction_deg(a), Vec3(0, 0, 1), 512, 64).x, 0.8, 1e-4);
  }
  EXPECT_EQ(l.eval(direction_deg(30), direction_deg(91)), Rgb(0.0f));
}

TEST(Lambert, WhiteFurnaceRenderIsRho) {
  // Cosine (BSDF) sampling of a constant environment has no variance: every
  // sample is rho L up to float round-off; MIS weights keep it exact too.
  for (double a : {0.0, 50.0, 85.0}) {
    for (Estimator e : {Estimator::Bsdf, Estimator::Mis, Estimator::Uniform}) {
      const auto est = test::white_furnace(R"({"type": "lambert", "albedo": 0.8})", a, 256, e);
      if (e == Estimator::Uniform) {
        EXPECT_TRUE(test::t_test(est, 0.8).passed) << a << ": " << test::t_test(est, 0.8).report;
        EXPECT_GT(est.stderr_, 1e-4);  // the uniform estimator is noisy, and still right
      } else {
        EXPECT_NEAR(est.mean, 0.8, 1e-5 * 0.8) << a << " " << to_string(e);
        EXPECT_LT(est.stderr_, 1e-6);
      }
    }
  }
}

}  // namespace
}  // namespace radiant
