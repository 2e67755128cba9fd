// Estimators against each other: on a scene with occlusion, several lights
// and a glossy material, every unbiased estimator gives the same pixel
// (pairwise two-sample t-tests); every estimator keeps every pixel finite on
// every test scene; and a render is the same for any thread count.
#include <radiant/image_io.h>

#include <gtest/gtest.h>

#include "integrators/estimator_support.h"

#include <cmath>
#include <fstream>

namespace radiant::test {
namespace {

// A glossy floor point half in the shadow of an occluder under a quad light,
// with a sphere light and a dim environment, seen through a 1x1 camera.
std::string occlusion_pixel_scene() {
  return "{" + pixel_camera({-1, 0.35, 0.3}) + R"(,
    "materials": {"m": {"type": "phong", "diffuse": 0.5, "specular": 0.3, "exponent": 20,
                        "variant": "normalized"},
                  "grey": {"type": "lambert", "albedo": 0.5}},
    "shapes": [)" + receiver_quad({0, 1, 0}, "m") + R"(,
      {"type": "quad", "corner": [-0.5, 0.5, -0.5], "edge_u": [0, 0, 1], "edge_v": [0.55, 0, 0], "material": "grey"}],
    "lights": [
      {"type": "quad", "corner": [-0.3, 1.0, -0.3], "edge_u": [0.6, 0, 0], "edge_v": [0, 0, 0.6], "radiance": 5},
      {"type": "sphere", "center": [0.9, 0.8, -0.4], "radius": 0.15, "radiance": 8},
      {"type": "environment", "radiance": 0.2}]})";
}

TEST(EstimatorAgreement, UnbiasedEstimatorsAgreePairwiseUnderOcclusion) {
  const Scene scene = scene_from_json(occlusion_pixel_scene());
  std::vector<Estimate> est;
  for (Estimator e : kUnbiasedEstimators) {
    const int spp = (e == Estimator::Light || e == Estimator::Mis) ? 30000 : 120000;
    est.push_back(render_estimate(scene, estimator_options(e, spp, SamplerType::Independent, 21)));
    std::printf("  %-10s %.6f +- %.6f\n", to_string(e).c_str(), est.back().mean, est.back().stderr_);
  }
  // 15 pairs, Sidak-corrected to 1e-3 overall.
  const double alpha = 1.0 - std::pow(1.0 - 1e-3, 1.0 / 15.0);
  for (size_t a = 0; a < est.size(); ++a)
    for (size_t b = a + 1; b < est.size(); ++b) {
      Estimate diff;
      diff.mean = est[a].mean - est[b].mean;
      diff.stderr_ = std::hypot(est[a].stderr_, est[b].stderr_);
      diff.n = std::min(est[a].n, est[b].n);
      const TTestResult t = t_test(diff, 0.0, alpha);
      EXPECT_TRUE(t.passed) << to_string(kUnbiasedEstimators[a]) << " vs " << to_string(kUnbiasedEstimators[b])
                            << ": " << t.report;
    }
  // The occlusion matters (the comparison is not of unoccluded values): the
  // unshadowed pixel is far brighter.
  RenderOptions o = estimator_options(Estimator::Mis, 30000, SamplerType::Independent, 21);
  o.shadows = false;
  const Estimate unshadowed = render_estimate(scene, o);
  EXPECT_GT(unshadowed.mean, est.back().mean * 1.3);
  // And the pairwise test sees a 3% difference between estimators.
  Estimate off = est.back();
  off.mean *= 1.03;
  Estimate diff{off.mean - est[3].mean, std::hypot(off.stderr_, est[3].stderr_), off.n};
  EXPECT_FALSE(t_test(diff, 0.0, alpha).passed);
}

// The scenes the estimator tests render, plus awkward ones: lights touching
// the receiver, a light straddling the floor, a tiny sphere light, a camera
// inside a sphere light, an environment map with one bright texel.
std::vector<std::string> finite_test_scenes(const std::filesystem::path& dir) {
  Image map(32, 16, {"R", "G", "B"});
  for (int c = 0; c < 3; ++c)
    for (int y = 0; y < 16; ++y)
      for (int x = 0; x < 32; ++x) map.at(c, x, y) = (x == 5 && y == 3) ? 5000.0f : 0.0f;
  write_image(map, (dir / "one_texel.exr").string());
  {
    std::ofstream obj(dir / "tri.obj");
    obj << "v -1.2 -0.3 -0.8\nv -1.2 0.9 0.1\nv -1.2 -0.3 0.9\nf 1 2 3\n";
  }
  const std::string camera =
      R"("camera": {"position": [0, 1.2, 3.2], "look_at": [0, 0.3, 0], "fov_y": 45, "resolution": [12, 9]})";
  const std::string materials = R"("materials": {
      "d": {"type": "lambert", "albedo": 0.7},
      "g": {"type": "phong", "diffuse": 0.2, "specular": 0.7, "exponent": 200, "variant": "normalized"},
      "c": {"type": "phong", "diffuse": 0.3, "specular": 0.5, "exponent": 5, "variant": "classic"},
      "b": {"type": "blinn_phong", "diffuse": 0.3, "specular": 0.5, "exponent": 40, "variant": "normalized"},
      "x": {"type": "ggx", "diffuse": 0.2, "specular": 0.9, "alpha_u": 0.02, "alpha_v": 0.3},
      "a": {"type": "ashikhmin_shirley", "diffuse": 0.4, "specular": 0.3, "nu": 10, "nv": 1000}})";
  const std::string floor =
      R"({"type": "quad", "corner": [-2, 0, 2], "edge_u": [4, 0, 0], "edge_v": [0, 0, -4], "material": "d"})";
  std::vector<std::string> scenes;
  for (const char* m : {"d", "g", "c", "b", "x", "a"}) {
    scenes.push_back("{" + camera + ", " + materials + R"(, "shapes": [)" + floor +
                     R"(, {"type": "sphere", "center": [0.6, 0.3, 0.2], "radius": 0.3, "material": ")" + m +
                     R"("}], "lights": [
        {"type": "sphere", "center": [-0.5, 0.25, 0.3], "radius": 0.25, "radiance": 4},
        {"type": "quad", "corner": [0.2, 0, -0.8], "edge_u": [0.8, 0, 0], "edge_v": [0, 0.6, 0], "radiance": 3},
        {"type": "mesh", "file": ")" + (dir / "tri.obj").string() + R"(", "radiance": 2},
        {"type": "sphere", "center": [0.3, 1.0, 0.8], "radius": 1e-4, "intensity": 0.5},
        {"type": "point", "position": [0, 2, 0], "intensity": 1},
        {"type": "environment", "file": ")" + (dir / "one_texel.exr").string() + R"("}]})");
  }
  // Inside a sphere light.
  scenes.push_back(R"({"camera": {"position": [0, 0.5, 0.5], "look_at": [0, 0, 0], "fov_y": 60,
      "resolution": [6, 6]}, "materials": {"d": {"type": "lambert", "albedo": 0.7}},
      "shapes": [{"type": "quad", "corner": [-0.3, 0, 0.3], "edge_u": [0.6, 0, 0], "edge_v": [0, 0, -0.6],
      "material": "d"}], "lights": [{"type": "sphere", "center": [0, 0, 0], "radius": 2, "radiance": 1},
      {"type": "environment", "radiance": 0.3}]})");
  scenes.push_back(occlusion_pixel_scene());
  return scenes;
}

TEST(EstimatorAgreement, EveryPixelIsFiniteForEveryEstimator) {
  const auto dir = test_temp_dir("finite");
  const auto scenes = finite_test_scenes(dir);
  for (size_t i = 0; i < scenes.size(); ++i) {
    const Scene scene = scene_from_json(scenes[i]);
    for (Estimator e : kUnbiasedEstimators) {
      for (SamplerType s : {SamplerType::Independent, SamplerType::Sobol}) {
        RenderOptions o = estimator_options(e, 8, s, 2);
        o.light_selection = i % 2 ? LightSelection::Power : LightSelection::All;
        const Image image = render(scene, o, {"stderr"});
        EXPECT_EQ(image.metadata.at("nonfinite_samples"), "0") << "scene " << i << " " << to_string(e);
        for (const auto& plane : image.planes)
          for (float v : plane) ASSERT_TRUE(std::isfinite(v) && v >= 0.0f) << "scene " << i << " " << to_string(e);
      }
    }
  }
}

TEST(EstimatorAgreement, SamePixelsForAnyThreadCount) {
  const auto dir = test_temp_dir("threads");
  const std::string json = finite_test_scenes(dir)[1];
  Scene scene = scene_from_json(json);
  scene.camera = Camera([&] {
    CameraDesc d = scene.camera.desc();
    d.width_px = 40;  // 3 x 2 tiles of 16 pixels
    d.height_px = 24;
    return d;
  }());
  for (SamplerType s : {SamplerType::Independent, SamplerType::Stratified, SamplerType::Sobol}) {
    for (Estimator e : {Estimator::Mis, Estimator::Bsdf}) {
      RenderOptions o = estimator_options(e, 6, s, 3);
      o.threads = 1;
      const Image one = render(scene, o, {"stderr"});
      o.threads = 2;
      const Image two = render(scene, o, {"stderr"});
      ASSERT_EQ(one.planes.size(), two.planes.size());
      for (size_t c = 0; c < one.planes.size(); ++c) EXPECT_EQ(one.planes[c], two.planes[c]) << to_string(s);
      EXPECT_EQ(one.metadata.at("mean_relative_stderr"), two.metadata.at("mean_relative_stderr"));
    }
  }
}

}  // namespace
}  // namespace radiant::test
