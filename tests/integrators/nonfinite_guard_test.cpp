// The render loop's last line of defence (docs/robustness.md): a sample that
// is NaN or infinite is replaced by 0 and counted in the header's
// nonfinite_samples, so no pixel is ever NaN or Inf. A test-only BSDF that
// returns NaN (or Inf) on the left half of a floor makes a known number of
// bad samples; the right half, Lambert, must keep its closed form.
#include <radiant/image_io.h>
#include <radiant/render.h>
#include <radiant/sampling.h>

#include <gtest/gtest.h>

#include "integrators/estimator_support.h"

#include <cmath>
#include <filesystem>
#include <limits>

namespace radiant::test {
namespace {

class PoisonedBsdf final : public Bsdf {
 public:
  explicit PoisonedBsdf(float value) : m_value(value) {}
  Rgb eval(Vec3, Vec3) const override { return Rgb(m_value); }
  std::optional<BsdfSample> sample(Vec3 wo, float, Vec2 u) const override {
    return sample_for(wo, square_to_cosine_hemisphere(u));
  }
  float pdf(Vec3, Vec3 wi) const override { return cosine_hemisphere_pdf(wi); }
  Rgb diffuse_albedo() const override { return Rgb(0.5f); }
  std::string name() const override { return "poisoned"; }

 private:
  float m_value;
};

// 8x8 pixels over x in [-1, 1] (image right = +x): columns 0-3 see the
// poisoned floor (x < 0), columns 4-7 the Lambert one, lit by a point light.
const char* kSplitFloor = R"({
    "camera": {"type": "orthographic", "position": [0, 3, 0], "look_at": [0, 0, 0], "up": [0, 0, -1],
               "height": 2, "resolution": [8, 8]},
    "materials": {"bad": {"type": "lambert", "albedo": 0.5}, "good": {"type": "lambert", "albedo": 0.5}},
    "shapes": [{"type": "quad", "corner": [-10, 0, -10], "edge_u": [0, 0, 20], "edge_v": [10, 0, 0], "material": "bad"},
               {"type": "quad", "corner": [0, 0, -10], "edge_u": [0, 0, 20], "edge_v": [10, 0, 0], "material": "good"}],
    "lights": [{"type": "point", "position": [0.5, 2, 0], "intensity": 4}]})";

Scene poisoned_scene(float value) {
  Scene scene = scene_from_json(kSplitFloor);
  for (size_t i = 0; i < scene.bsdfs.size(); ++i)
    if (scene.bsdf_names[i] == "bad") scene.bsdfs[i] = std::make_unique<PoisonedBsdf>(value);
  return scene;
}

void check_guard(float value, const char* what) {
  const Scene scene = poisoned_scene(value);
  const int spp = 4;
  const Image image = render(scene, estimator_options(Estimator::Mis, spp, SamplerType::Independent, 3), {"stderr"});
  // Every sample of the 32 left pixels is bad.
  EXPECT_EQ(image.metadata.at("nonfinite_samples"), std::to_string(4 * 8 * spp)) << what;
  for (const auto& plane : image.planes)
    for (float v : plane) ASSERT_TRUE(std::isfinite(v)) << what;
  for (int y = 0; y < 8; ++y) {
    for (int x = 0; x < 8; ++x) {
      const float v = image.at(0, x, y);
      if (x < 4) {
        EXPECT_EQ(v, 0.0f) << what << " pixel " << x << "," << y;
        continue;
      }
      // The Lambert half is untouched (lit); its value is checked against
      // the closed form in the test below.
      EXPECT_GT(v, 0.0f) << what << " pixel " << x << "," << y;
    }
  }
  // The header of the written EXR carries the count.
  const auto dir = test_temp_dir(std::string("guard_") + what);
  const std::string path = (dir / "guard.exr").string();
  write_image(image, path);
  const Image back = read_image(path);
  EXPECT_EQ(back.metadata.at("nonfinite_samples"), std::to_string(4 * 8 * spp)) << what;
  std::filesystem::remove_all(dir);
}

TEST(NonfiniteGuard, NanSamplesAreCountedAndZeroed) { check_guard(std::numeric_limits<float>::quiet_NaN(), "nan"); }

TEST(NonfiniteGuard, InfiniteSamplesAreCountedAndZeroed) { check_guard(std::numeric_limits<float>::infinity(), "inf"); }

TEST(NonfiniteGuard, CleanSceneCountsNothingAndLambertHalfIsExact) {
  // The same scene with the Lambert material on both halves: no bad sample,
  // and the right half matches the point-light closed form at its pixels'
  // mean (a 1x1 probe on the floor at x = 0.6).
  Scene scene = scene_from_json(kSplitFloor);
  const Image image = render(scene, estimator_options(Estimator::Mis, 4, SamplerType::Independent, 3), {});
  EXPECT_EQ(image.metadata.at("nonfinite_samples"), "0");
  CameraDesc c;
  c.projection = Projection::Orthographic;
  c.position = Vec3(0.6f, 3.0f, 0.1f);
  c.look_at = Vec3(0.6f, 0.0f, 0.1f);
  c.up = Vec3(0, 0, -1);
  c.height = 1e-4f;
  c.width_px = c.height_px = 1;
  scene.camera = Camera(c);
  const Estimate e = render_estimate(scene, estimator_options(Estimator::Mis, 4, SamplerType::Independent, 3));
  const glm::dvec3 d = glm::dvec3(0.5, 2, 0) - glm::dvec3(0.6, 0, 0.1);
  const double expected = 0.5 / M_PI * 4.0 * (d.y / glm::length(d)) / glm::dot(d, d);
  EXPECT_TRUE(render_t_test(e, expected, 1e-4).passed) << e.mean << " against " << expected;
  // The poisoned scene gives the same value there: the guard zeroes the bad
  // samples only.
  Scene poisoned = poisoned_scene(std::numeric_limits<float>::quiet_NaN());
  poisoned.camera = scene.camera;
  const Estimate p = render_estimate(poisoned, estimator_options(Estimator::Mis, 4, SamplerType::Independent, 3));
  EXPECT_EQ(p.mean, e.mean);
}

}  // namespace
}  // namespace radiant::test
