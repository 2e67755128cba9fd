// The stability scenes (scenes/stability/, docs/stability.md): what must hold
// whatever the estimator and sampler, never timings. Every sample is finite,
// and the robust estimators (light, mis), and for the benign cases every
// estimator, are unbiased against the closed form: the image mean agrees with
// the analytic image's within a t-test built from both stderr AOVs.
#include "tools/image_metrics.h"

#include <radiant/render.h>
#include <radiant/scene_file.h>
#include <radiant/scene_loader.h>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

namespace radiant {
namespace {

std::string scene_path(const std::string& name) {
  return std::string(RADIANT_SOURCE_DIR) + "/scenes/stability/" + name + ".json";
}

Image render_with(const Scene& scene, Estimator e, SamplerType s, int spp, uint64_t seed = 5) {
  RenderOptions o;
  o.estimator = e;
  o.sampler = s;
  o.spp = spp;
  o.seed = seed;
  o.shadows = false;  // the closed form is unshadowed
  o.quiet = true;
  return render(scene, o, {"stderr"});
}

bool all_finite(const Image& image) {
  if (image.metadata.count("nonfinite_samples") && image.metadata.at("nonfinite_samples") != "0") return false;
  for (const auto& plane : image.planes)
    for (float v : plane)
      if (!std::isfinite(v)) return false;
  return true;
}

struct Case {
  const char* name;
  bool every_estimator_unbiased;  // false where direction sampling practically never finds the light
};

const Case kCases[] = {
    {"tiny_sphere_light", false}, {"small_sphere_bsdf", false}, {"sharp_phong_large_quad", false},
    {"horizon_straddle", true},   {"grazing_80", true},         {"grazing_85", true},
    {"grazing_89_9", true},       {"point_near_area", true},
};

TEST(Stability, EverySampleFiniteAndRobustEstimatorsUnbiased) {
  const Estimator all[] = {Estimator::Uniform, Estimator::Cosine, Estimator::Bsdf,
                           Estimator::Light,   Estimator::LightArea, Estimator::Mis};
  for (const Case& c : kCases) {
    const Scene scene = load_scene(scene_path(c.name));
    RenderOptions ro;
    ro.estimator = Estimator::Analytic;
    ro.spp = 64;
    ro.seed = 99;
    const Image reference = render(scene, ro, {"stderr"});
    ASSERT_TRUE(all_finite(reference)) << c.name;
    for (Estimator e : all) {
      const Image image = render_with(scene, e, SamplerType::Independent, 32);
      EXPECT_TRUE(all_finite(image)) << c.name << " " << to_string(e);
      const bool robust = e == Estimator::Light || e == Estimator::Mis;
      if (!robust && !c.every_estimator_unbiased) continue;
      const BiasResult b = image_bias(image, reference);
      // |z| < 4: a t-test at about 1e-4 significance (many pixels: normal).
      EXPECT_LT(std::abs(b.z), 4.0) << c.name << " " << to_string(e) << ": mean " << b.mean_a << " against "
                                    << b.mean_b << " (stderr " << b.stderr_ << ")";
    }
  }
}

TEST(Stability, BiasTestRejectsAWrongReference) {
  // The same comparison against a reference scaled by 3% fails: the test
  // above has the power to see a 3% bias.
  const Scene scene = load_scene(scene_path("horizon_straddle"));
  RenderOptions ro;
  ro.estimator = Estimator::Analytic;
  ro.spp = 64;
  Image reference = render(scene, ro, {"stderr"});
  for (int c = 0; c < 3; ++c)
    for (float& v : reference.planes[c]) v *= 1.03f;
  const Image image = render_with(scene, Estimator::Mis, SamplerType::Independent, 64);
  EXPECT_GT(std::abs(image_bias(image, reference).z), 4.0);
}

TEST(Stability, GouraudMissesTheHighlightPhongInterpolationKeepsIt) {
  // On the coarse sphere the Phong mode (per-pixel normals) matches the
  // closed form on the same mesh; Gouraud loses most of the highlight.
  const Scene scene = load_scene(scene_path("gouraud_coarse_highlight"));
  RenderOptions o;
  o.spp = 16;
  o.shadows = false;
  o.estimator = Estimator::Analytic;
  const Image reference = render(scene, o, {});
  o.estimator = Estimator::Mis;
  o.shading = ShadingMode::Phong;
  const Image phong = render(scene, o, {});
  o.shading = ShadingMode::Gouraud;
  const Image gouraud = render(scene, o, {});
  ASSERT_TRUE(all_finite(phong) && all_finite(gouraud));
  const double e_phong = compare_images(phong, reference, "phong", "analytic").overall.rel_mse;
  const double e_gouraud = compare_images(gouraud, reference, "gouraud", "analytic").overall.rel_mse;
  EXPECT_LT(e_phong, 1e-4);
  EXPECT_GT(e_gouraud, 100 * e_phong);
}

}  // namespace
}  // namespace radiant
