// The environment light on real HDR photographs: the CC0 latitude-longitude
// maps Debian's blender-data ships (tools/test.sh installs it). A sunset
// with the sun in the frame has a dynamic range no synthetic sky here has.
#include <radiant/image_io.h>
#include <radiant/integrator.h>

#include "support/scene_support.h"
#include "support/stats.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace radiant {
namespace {

const char* kMapDir = "/usr/share/blender/datafiles/studiolights/world/";

// Irradiance on a receiver of normal n from the map, by quadrature over its
// texels (4 x 4 points per texel, d(omega) = sin(theta) dtheta dphi), with the
// SPEC.md mapping: d = (sin(theta) sin(phi), cos(theta), -sin(theta) cos(phi)).
double irradiance_by_quadrature(const Image& map, Vec3d n) {
  const int w = map.width, h = map.height;
  const int r = map.channel("R");
  double e = 0.0;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const double l = map.at(r, x, y);
      if (l == 0.0) continue;
      double cell = 0.0;
      for (int a = 0; a < 4; ++a) {
        const double theta = M_PI * (y + (a + 0.5) / 4) / h;
        for (int b = 0; b < 4; ++b) {
          const double phi = 2 * M_PI * (x + (b + 0.5) / 4) / w;
          const Vec3d d(std::sin(theta) * std::sin(phi), std::cos(theta), -std::sin(theta) * std::cos(phi));
          cell += std::max(0.0, glm::dot(n, d)) * std::sin(theta);
        }
      }
      e += l * cell * (M_PI / h) * (2 * M_PI / w) / 16.0;
    }
  }
  return e;
}

// A Lambert quad of albedo 1 through the receiver, seen by a 1x1 orthographic
// camera along its normal (tilted by `tilt` degrees about z).
std::string plane_scene(const std::string& map, float tilt) {
  const float t = radians(tilt);
  const Vec3 n(-std::sin(t), std::cos(t), 0.0f), u(std::cos(t), std::sin(t), 0.0f), v(0, 0, 1);
  const Vec3 corner = -u - v;
  const auto vec = [](Vec3 a) {
    return "[" + std::to_string(a.x) + "," + std::to_string(a.y) + "," + std::to_string(a.z) + "]";
  };
  return R"({"camera": {"type": "orthographic", "position": )" + vec(n) + R"(, "look_at": [0, 0, 0],
      "up": [0, 0, -1], "height": 1e-3, "resolution": [1, 1]},
    "materials": {"white": {"type": "lambert", "albedo": 1}},
    "shapes": [{"type": "quad", "corner": )" + vec(corner) + R"(, "edge_u": )" + vec(2.0f * v) +
         R"(, "edge_v": )" + vec(2.0f * u) + R"(, "material": "white"}],
    "lights": [{"type": "environment", "file": ")" + map + R"("}]})";
}

TEST(EnvironmentRealMap, LightAndMisMatchTheQuadrature) {
  const std::string path = std::string(kMapDir) + "sunset.exr";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " missing: tools/test.sh installs blender-data";
  const Image map = read_image(path);
  for (float tilt : {0.0f, 60.0f}) {
    const float t = radians(tilt);
    const double expected = irradiance_by_quadrature(map, Vec3d(-std::sin(t), std::cos(t), 0.0)) / M_PI;
    const Scene scene = test::scene_from_json(plane_scene(path, tilt));
    for (Estimator e : {Estimator::Light, Estimator::Mis}) {
      RenderOptions o;
      o.estimator = e;
      o.sampler = SamplerType::Independent;
      o.spp = 20000;
      o.seed = 3;
      const test::Estimate est = test::render_pixel(scene, o);
      const test::TTestResult r = test::t_test(est, expected);
      EXPECT_TRUE(r.passed) << "tilt " << tilt << ", " << to_string(e) << ": " << r.report;
      // The test can tell: a 5% error would be rejected.
      EXPECT_FALSE(test::t_test(est, expected * 1.05).passed) << to_string(e) << ": " << est.stderr_;
    }
  }
}

TEST(EnvironmentRealMap, CosineSamplingMissesTheSunThatLightSamplingFinds) {
  // The plane tilted towards the setting sun: most of its light comes from
  // the sun's few texels. Cosine sampling, unbiased but heavy-tailed, has not
  // found them at 20000 samples (its estimate is low and its own standard
  // error does not show it: the stability study's failure mode); sampling the
  // map's luminance has.
  const std::string path = std::string(kMapDir) + "sunset.exr";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " missing: tools/test.sh installs blender-data";
  const Image map = read_image(path);
  const float t = radians(60.0f);
  const double expected = irradiance_by_quadrature(map, Vec3d(-std::sin(t), std::cos(t), 0.0)) / M_PI;
  const Scene scene = test::scene_from_json(plane_scene(path, 60.0f));
  RenderOptions o;
  o.sampler = SamplerType::Independent;
  o.spp = 20000;
  o.seed = 3;
  o.estimator = Estimator::Light;
  const test::Estimate light = test::render_pixel(scene, o);
  o.estimator = Estimator::Cosine;
  const test::Estimate cosine = test::render_pixel(scene, o);
  EXPECT_LT(std::abs(light.mean - expected), 0.01 * expected) << light.mean << " vs " << expected;
  EXPECT_GT(std::abs(cosine.mean - expected), 0.05 * expected) << cosine.mean << " vs " << expected;
}

}  // namespace
}  // namespace radiant
