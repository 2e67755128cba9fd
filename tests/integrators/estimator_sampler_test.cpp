// The samplers inside the renderer: on an unoccluded Lambert floor under a
// quad light, images at equal spp are closer to the analytic reference with
// sobol and stratified than with independent samples. This fails if the
// renderer or the integrator reuse dimensions (camera and light samples
// correlated) or stop stratifying them. With one randomisation per pixel
// (--replicates 1) and with the default 8 replicates (each replicate has 8
// of the 64 samples: QMC still gains, less; docs/convergence.md).
#include <gtest/gtest.h>

#include "integrators/estimator_support.h"

#include <cmath>

namespace radiant::test {
namespace {

double rms_difference(const Image& a, const Image& b) {
  double sum = 0.0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      const double d = a.at(0, x, y) - b.at(0, x, y);
      sum += d * d;
    }
  return std::sqrt(sum / (a.width * a.height));
}

TEST(EstimatorSamplers, QmcSamplersLowerTheImageErrorAtEqualSpp) {
  const Scene scene = scene_from_json(kTiltedQuadLightFloor);
  // The reference: the closed form at every camera sample, 1024 sobol
  // samples per pixel (only the pixel footprint is sampled).
  const Image reference = render(scene, estimator_options(Estimator::Analytic, 1024, SamplerType::Sobol, 7), {});
  for (Estimator e : {Estimator::Light, Estimator::Mis, Estimator::Cosine}) {
    for (int replicates : {1, 8}) {
      double err[3];
      const SamplerType types[] = {SamplerType::Independent, SamplerType::Stratified, SamplerType::Sobol};
      for (int t = 0; t < 3; ++t) {
        RenderOptions o = estimator_options(e, 64, types[t], 3);
        o.replicates = replicates;
        err[t] = rms_difference(render(scene, o, {}), reference);
      }
      std::printf("  %-7s R=%d rms error at 64 spp: independent %.3e, stratified %.3e, sobol %.3e\n",
                  to_string(e).c_str(), replicates, err[0], err[1], err[2]);
      // Light sampling is smooth here (a factor of ~10 measured with one
      // randomisation, ~3-7 with 8 replicates of 8 samples); a cosine
      // direction sees the light's edge, a discontinuity (~1.4 with one
      // randomisation; with 8 replicates no gain is left to test).
      if (replicates == 8 && e == Estimator::Cosine) continue;
      const double gain = e == Estimator::Cosine ? 0.85 : replicates == 1 ? 0.3 : 0.5;
      EXPECT_LT(err[1], gain * err[0]) << to_string(e) << " R=" << replicates;
      EXPECT_LT(err[2], gain * err[0]) << to_string(e) << " R=" << replicates;
    }
  }
}

}  // namespace
}  // namespace radiant::test
