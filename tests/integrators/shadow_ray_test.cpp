// Shadow rays to a light's own surface: a floor lit by a tilted quad light
// at grazing angles, with no occluder, must match the unshadowed closed form.
// A shadow ray that left the offset origin along wi (parallel to the true
// segment) met the light's plane short of the sampled point and shadowed
// about 2% of this image; the ray now aims at the point itself.
#include <radiant/render.h>

#include <gtest/gtest.h>

#include "integrators/estimator_support.h"

#include <cmath>

namespace radiant::test {
namespace {

TEST(ShadowRays, GrazingQuadLightDoesNotShadowItself) {
  const Scene scene = scene_from_json(kTiltedQuadLightFloor);
  // The same camera samples in both (same sampler and seed): the difference is
  // the light estimate's noise alone, which the stderr AOV bounds.
  const Image reference = render(scene, estimator_options(Estimator::Analytic, 1024, SamplerType::Independent, 5), {});
  for (Estimator e : {Estimator::LightArea, Estimator::Light, Estimator::Mis}) {
    RenderOptions o = estimator_options(e, 1024, SamplerType::Independent, 5);
    const Image img = render(scene, o, {"stderr"});
    const int se = img.channel("stderr.R");
    double diff = 0.0, var = 0.0, mean = 0.0;
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x) {
        diff += img.at(0, x, y) - reference.at(0, x, y);
        var += double(img.at(se, x, y)) * img.at(se, x, y);
        mean += reference.at(0, x, y);
      }
    const double n = img.width * img.height;
    diff /= n;
    mean /= n;
    const double stderr_mean = std::sqrt(var) / n;
    // The old 2% loss is more than 20 standard errors here.
    ASSERT_LT(20.0 * stderr_mean, 0.02 * mean) << to_string(e);
    EXPECT_LT(std::abs(diff), 4.0 * stderr_mean + 1e-4 * mean)
        << to_string(e) << ": mean " << mean << ", difference " << diff << " +- " << stderr_mean;
  }
}

}  // namespace
}  // namespace radiant::test
