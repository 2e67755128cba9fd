// The per-pixel error estimate: the `stderr` AOV is the standard error of
// the pixel's mean (it matches the spread of independent renders), and the
// header's mean_relative_stderr is its luminance over the mean's.
#include <gtest/gtest.h>

#include "integrators/estimator_support.h"

#include <cmath>

namespace radiant::test {
namespace {

const char* kScene = R"({"camera": {"type": "orthographic", "position": [-2.6, 1.2, 0.8], "look_at": [0, 0, 0],
    "height": 0.001, "resolution": [1, 1]},
  "materials": {"m": {"type": "lambert", "albedo": [0.8, 0.5, 0.3]}},
  "shapes": [{"type": "quad", "corner": [-0.05, 0, -0.05], "edge_u": [0, 0, 0.1], "edge_v": [0.1, 0, 0],
              "material": "m"},
             {"type": "quad", "corner": [-0.5, 0.5, -0.5], "edge_u": [0, 0, 1], "edge_v": [0.55, 0, 0],
              "material": "m"}],
  "lights": [{"type": "quad", "corner": [-0.3, 1.0, -0.3], "edge_u": [0.6, 0, 0], "edge_v": [0, 0, 0.6],
              "radiance": 5}]})";

TEST(EstimatorStderr, StderrAovMatchesTheSpreadOfIndependentRenders) {
  const Scene scene = scene_from_json(kScene);
  for (Estimator e : {Estimator::Mis, Estimator::Cosine}) {
    const int runs = 60, spp = 400;
    double sum = 0.0, sum2 = 0.0, reported = 0.0;
    for (int r = 0; r < runs; ++r) {
      const Estimate est = render_estimate(scene, estimator_options(e, spp, SamplerType::Independent, 100 + r));
      sum += est.mean;
      sum2 += est.mean * est.mean;
      reported += est.stderr_;
    }
    const double mean = sum / runs;
    const double spread = std::sqrt((sum2 - runs * mean * mean) / (runs - 1));
    reported /= runs;
    std::printf("  %-8s spread of %d means %.4e, mean reported stderr %.4e\n", to_string(e).c_str(), runs, spread,
                reported);
    // The sample standard deviation of 60 means is known to about 10%.
    EXPECT_GT(reported, 0.0);
    EXPECT_NEAR(spread / reported, 1.0, 0.3) << to_string(e);
  }
}

TEST(EstimatorStderr, HeaderCarriesTheMeanRelativeStderr) {
  const Scene scene = scene_from_json(kScene);
  RenderStats stats;
  const Image image = render(scene, estimator_options(Estimator::Mis, 256, SamplerType::Independent, 3), {"stderr"},
                             &stats);
  const Rgb mean = image.rgb(0, 0);
  const int c = image.channel("stderr.R");
  ASSERT_GE(c, 0);
  const Rgb se(image.at(c, 0, 0), image.at(c + 1, 0, 0), image.at(c + 2, 0, 0));
  const double expected = luminance(se) / luminance(mean);
  EXPECT_GT(expected, 0.0);
  EXPECT_NEAR(stats.mean_relative_stderr, expected, 1e-5 * expected);
  EXPECT_NEAR(std::stod(image.metadata.at("mean_relative_stderr")), expected, 1e-5 * expected);
}

}  // namespace
}  // namespace radiant::test
