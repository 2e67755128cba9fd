// The spherical-harmonics control variate of --estimator cv for textured
// environments over Lambert receivers (src/integrators/sh_control_variate.h):
// exact (zero variance) for a constant map with nothing in the way, and
// unbiased, by t-tests that can see a 1% error, on the bench sky
// (scenes/bench/sky.hdr: a gradient and a small sun) and on the sunset
// photograph of blender-data, unoccluded and under an opaque half-plane.
// References by quadrature over the map's texels, here (not by the code).
#include <radiant/image_io.h>

#include <gtest/gtest.h>

#include "integrators/estimator_support.h"
#include "integrators/sh_control_variate.h"
#include "lights/environment.h"
#include "lights/light_test_support.h"
#include "support/stats.h"

#include <cmath>
#include <filesystem>
#include <functional>

namespace radiant::test {
namespace {

using DVec3 = glm::dvec3;
constexpr double kAlpha = 1e-4;
constexpr double kAlbedo = 0.8;
const char* kSunset = "/usr/share/blender/datafiles/studiolights/world/sunset.exr";
std::string sky_map() { return std::string(RADIANT_SOURCE_DIR) + "/scenes/bench/sky.hdr"; }

// An opaque rectangle at y = 0.5 over x in [x0, 3], z in [-3, 3] (none for
// x0 = inf): the directions from the origin that it hides.
using Blocked = std::function<bool(DVec3)>;
Blocked half_plane(double x0) {
  return [x0](DVec3 u) {
    if (!(u.y > 0.0)) return false;
    const double x = 0.5 * u.x / u.y, z = 0.5 * u.z / u.y;
    return x >= x0 && x <= 3.0 && std::abs(z) <= 3.0;
  };
}

// The receiver (normal n) at the origin seen along n, lit by the map, with
// the half-plane occluder unless x0 is infinite.
std::string scene_json(const std::string& map, DVec3 n, double x0) {
  std::string shapes = receiver_quad(n, "m");
  if (std::isfinite(x0)) {
    shapes += R"(, {"type": "quad", "corner": )" + json_vec({x0, 0.5, -3.0}) +
              R"(, "edge_u": [0, 0, 6], "edge_v": )" + json_vec({3.0 - x0, 0.0, 0.0}) + R"(, "material": "m"})";
  }
  return "{" + pixel_camera(n) + R"(, "materials": {"m": {"type": "lambert", "albedo": 0.8}}, "shapes": [)" +
         shapes + R"(], "lights": [{"type": "environment", "file": ")" + map + R"("}]})";
}

// (rho / pi) sum over texels of L_R int max(0, n . u) [not blocked] du,
// 8 x 8 midpoints per texel (SPEC.md's mapping).
double reference(const Image& map, DVec3 n, const Blocked& blocked) {
  const int w = map.width, h = map.height, r = map.channel("R"), k = 8;
  double e = 0.0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double l = map.at(r, x, y);
      double cell = 0.0;
      for (int a = 0; a < k; ++a) {
        const double theta = M_PI * (y + (a + 0.5) / k) / h;
        for (int b = 0; b < k; ++b) {
          const double phi = 2 * M_PI * (x + (b + 0.5) / k) / w;
          const DVec3 u(std::sin(theta) * std::sin(phi), std::cos(theta), -std::sin(theta) * std::cos(phi));
          if (!blocked(u)) cell += std::max(0.0, glm::dot(n, u)) * std::sin(theta);
        }
      }
      e += std::max(0.0, l) * cell * (M_PI / h) * (2 * M_PI / w) / (k * k);
    }
  return kAlbedo / M_PI * e;
}

// cv against the quadrature: a t-test that can see an error of `detectable`.
void check_unbiased(const std::string& map_path, DVec3 n, double x0, int spp, double detectable,
                    const std::string& what) {
  SCOPED_TRACE(what);
  const Blocked open = [](DVec3) { return false; };
  const double expected = reference(read_image(map_path), n, std::isfinite(x0) ? half_plane(x0) : open);
  const Scene scene = scene_from_json(scene_json(map_path, n, x0));
  const Estimate est = render_estimate(scene, estimator_options(Estimator::Cv, spp, SamplerType::Independent, 5));
  std::printf("  %-40s mean %.6f expected %.6f rel.stderr %.2e\n", what.c_str(), est.mean, expected,
              est.stderr_ / expected);
  const TTestResult t = render_t_test(est, expected, kAlpha);
  EXPECT_TRUE(t.passed) << t.report;
  EXPECT_FALSE(render_t_test(est, expected * (1.0 + detectable), kAlpha).passed) << "cannot see " << detectable;
  EXPECT_FALSE(render_t_test(est, expected * (1.0 - detectable), kAlpha).passed) << "cannot see " << detectable;
}

const DVec3 kUp(0, 1, 0);
constexpr double kOpen = INFINITY;

TEST(EstimatorCvSh, ConstantMapUnoccludedHasNoVarianceAndEqualsTheAnalyticResult) {
  // A textured (not constant) environment whose texels are all 0.6: the map
  // is sampled by its texel distribution (uniform over the sphere), so F
  // varies with the cosine, but G is the constant exactly and X = U_G.
  const auto dir = test_temp_dir("cv_sh_constant");
  Image map(8, 4, {"R", "G", "B"});
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 8; ++x)
      for (int c = 0; c < 3; ++c) map.at(c, x, y) = 0.6f;
  const std::string path = (dir / "constant.exr").string();
  write_image(map, path);
  const Scene scene = scene_from_json(scene_json(path, glm::normalize(DVec3(0.3, 1.0, -0.2)), kOpen));
  const double analytic = kAlbedo * 0.6;  // rho L, the constant environment's closed form
  for (SamplerType s : {SamplerType::Sobol, SamplerType::Independent}) {
    const Estimate cv = render_estimate(scene, estimator_options(Estimator::Cv, 64, s, 2));
    EXPECT_LE(cv.stderr_, 1e-6 * analytic) << to_string(s);
    EXPECT_NEAR(cv.mean, analytic, 1e-6 * analytic) << to_string(s);
    // Without the control variate the same samples do have a spread.
    const Estimate light = render_estimate(scene, estimator_options(Estimator::Light, 64, s, 2));
    EXPECT_GT(light.stderr_, 1e-3 * analytic) << to_string(s);
  }
}

// sh_sample's directions against the mixture density the header states,
// p = (p_map + max(0, cos) / pi) / 2, written out here from the map's own
// pdf_li (itself chi-square tested in environment_test.cpp), on a smooth
// sky with a bright region over a tilted receiver; the pdf each sample
// reports must be that density too. The same samples under a 70/30 mixture
// must be rejected (the test's power).
TEST(EstimatorCvSh, Chi2SamplesFollowTheMixtureDensity) {
  const int w = 32, h = 16;
  std::vector<Rgb> texels(size_t(w) * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const Vec3 d = EnvironmentLight::uv_to_direction({(x + 0.5f) / w, (y + 0.5f) / h});
      const float sun = std::exp(6.0f * (glm::dot(d, glm::normalize(Vec3(1, 1, 0.3f))) - 1.0f));
      texels[size_t(y) * w + x] = Rgb(0.05f + 3.0f * sun, 0.1f + 2.0f * sun, 0.2f + std::max(0.0f, d.y));
    }
  const EnvironmentLight env(w, h, texels);
  SurfaceHit hit;
  hit.ns = hit.ng = glm::normalize(Vec3(0.3f, 1.0f, -0.2f));
  const ShadingPoint sp = hit.shading_point();
  const auto mixture = [&](double weight_map) {
    return [&env, sp, weight_map](Vec3 wi) {
      const double map = env.pdf_li(sp, wi, LightHit{}, LightStrategy::Best);
      return weight_map * map + (1.0 - weight_map) * std::max(0.0, double(glm::dot(wi, sp.n))) / M_PI;
    };
  };
  // The histogram is taken in the map's own (u, v), linearly onto the
  // sphere (latlong_map), where the density is bounded at the poles.
  const DirectionMap latlong = latlong_map();
  int checked = 0;
  double worst = 0.0;
  const auto sample = [&](Vec2 u, float) -> std::optional<Vec3> {
    const auto s = sh_sample(env, hit, u);
    if (!s) return std::nullopt;
    worst = std::max(worst, std::abs(double(s->pdf) / mixture(0.5)(s->wi) - 1.0));
    ++checked;
    return latlong.forward(s->wi);
  };
  const auto mapped_pdf = [&](double weight_map) {
    return [&latlong, density = mixture(weight_map)](Vec3 w2) {
      const auto m = latlong.inverse(w2);
      return m ? density(m->wi) * m->jacobian : 0.0;
    };
  };
  Chi2Options options;
  options.sub = 16;
  options.tests = 2;
  const Chi2Result right = chi2_test(sample, mapped_pdf(0.5), options);
  EXPECT_TRUE(right.passed) << right.report;
  EXPECT_GT(checked, options.sample_count / 2);
  EXPECT_LT(worst, 1e-4) << "a sample's pdf is not the mixture's density";
  const Chi2Result wrong = chi2_test(sample, mapped_pdf(0.7), options);
  EXPECT_FALSE(wrong.passed) << "cannot tell a 70/30 mixture from 50/50";
}

TEST(EstimatorCvSh, AutoLeavesTexturedMapsToMisAndTheHeaderSaysSo) {
  const Scene scene = scene_from_json(scene_json(sky_map(), kUp, kOpen));
  RenderOptions o = estimator_options(Estimator::Cv, 1);
  EXPECT_EQ(render(scene, o, {}).metadata.at("light_estimators"),
            "lights[0] environment: cv (order-2 spherical harmonics, n = 2) on lambert, else mis");
  o.estimator = Estimator::Auto;
  EXPECT_EQ(render(scene, o, {}).metadata.at("light_estimators"), "lights[0] environment: mis");
  const Estimate a = render_estimate(scene, estimator_options(Estimator::Auto, 64, SamplerType::Sobol, 2));
  const Estimate m = render_estimate(scene, estimator_options(Estimator::Mis, 64, SamplerType::Sobol, 2));
  EXPECT_EQ(a.mean, m.mean);
}

TEST(EstimatorCvSh, UnbiasedOnTheSkyMapUnoccludedAndOccluded) {
  check_unbiased(sky_map(), kUp, kOpen, 20000, 0.01, "sky, unoccluded");
  check_unbiased(sky_map(), glm::normalize(DVec3(0.6, 0.3, -0.4)), kOpen, 100000, 0.01, "sky, tilted, unoccluded");
  check_unbiased(sky_map(), kUp, 0.5, 20000, 0.01, "sky, half-plane (sun visible)");
  check_unbiased(sky_map(), kUp, 0.2, 200000, 0.03, "sky, half-plane (sun hidden)");
}

TEST(EstimatorCvSh, UnbiasedOnTheSunsetPhotograph) {
  if (!std::filesystem::exists(kSunset)) GTEST_SKIP() << kSunset << " missing: tools/test.sh installs blender-data";
  const DVec3 towards_sun(-std::sin(M_PI / 3), std::cos(M_PI / 3), 0.0);
  // A photograph's detail is far from order 2: the control removes little
  // here, and 40000 samples see a 3% error.
  check_unbiased(kSunset, towards_sun, kOpen, 40000, 0.03, "sunset, tilted 60 degrees, unoccluded");
  check_unbiased(kSunset, kUp, 0.2, 40000, 0.03, "sunset, half-plane");
}

}  // namespace
}  // namespace radiant::test
