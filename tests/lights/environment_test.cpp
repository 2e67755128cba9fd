#include "lights/environment.h"

#include <radiant/error.h>
#include <radiant/film.h>
#include <radiant/hash.h>
#include <radiant/image_io.h>
#include <radiant/scene.h>
#include <radiant/scene_file.h>
#include <radiant/scene_loader.h>

#include "lights/light_test_support.h"
#include "support/scene_support.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace radiant {
namespace {

// A smooth sky: a bright region around +x+y, a gradient and a dim ground.
std::vector<Rgb> smooth_sky(int w, int h) {
  std::vector<Rgb> t(size_t(w) * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const Vec3 d = EnvironmentLight::uv_to_direction({(x + 0.5f) / w, (y + 0.5f) / h});
      const float sun = std::exp(4.0f * (glm::dot(d, glm::normalize(Vec3(1, 1, 0.3f))) - 1.0f));
      t[size_t(y) * w + x] = Rgb(0.1f + 2.0f * sun, 0.2f + 1.5f * sun, 0.3f + std::max(0.0f, d.y));
    }
  return t;
}

// One texel (bx, by) of radiance `bright` in a faint (or black) background.
std::vector<Rgb> one_pixel(int w, int h, int bx, int by, float bright, float background) {
  std::vector<Rgb> t(size_t(w) * h, Rgb(background));
  t[size_t(by) * w + bx] = Rgb(bright);
  return t;
}

const ShadingPoint kTilted{Vec3(0.0f), glm::normalize(Vec3(0.3f, 1, -0.2f)), glm::normalize(Vec3(0.3f, 1, -0.2f))};

test::HitFunction no_hit() {
  return [](Vec3, Vec3) { return std::optional<LightHit>(LightHit{}); };
}

// Chi-square over the texels themselves: observed samples per texel against
// N times the integral of pdf_li over the texel, by a 4 x 4 midpoint rule in
// (u, v) with d(omega) = 2 pi^2 sin(theta) du dv (in cos(theta) the lat-long
// density's 1 / sin(theta) near the poles defeats the quadrature); cells
// expected below 5 are pooled.
test::Chi2Result texel_chi2(const Light& light, int w, int h, int n, int tests) {
  std::vector<double> observed(size_t(w) * h, 0.0), expected(size_t(w) * h, 0.0);
  for (int i = 0; i < n; ++i) {
    const uint64_t k = hash_values(uint64_t(i), 4242u);
    const auto s = light.sample_li(kTilted, {bits_to_unit_float(uint32_t(k)), bits_to_unit_float(uint32_t(k >> 32))},
                                   LightStrategy::Best);
    if (!s) continue;
    const Vec2 uv = EnvironmentLight::direction_to_uv(s->wi);
    observed[size_t(std::min(int(uv.y * h), h - 1)) * w + std::min(int(uv.x * w), w - 1)] += 1.0;
  }
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      double sum = 0.0;
      for (int a = 0; a < 4; ++a)
        for (int b = 0; b < 4; ++b) {
          const double theta = M_PI * (y + (a + 0.5) / 4) / h, phi = 2 * M_PI * (x + (b + 0.5) / 4) / w;
          // u = atan2(d.x, -d.z) / (2 pi) = phi / (2 pi): d = (sin sin(phi), cos, -sin cos(phi)).
          const Vec3 d(Vec3d(std::sin(theta) * std::sin(phi), std::cos(theta), -std::sin(theta) * std::cos(phi)));
          sum += light.pdf_li(kTilted, d, LightHit{}, LightStrategy::Best) * 2 * M_PI * M_PI * std::sin(theta);
        }
      expected[size_t(y) * w + x] = n * sum / (16.0 * w * h);
    }
  }
  std::vector<size_t> order(expected.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return expected[a] < expected[b]; });
  double pool_o = 0, pool_e = 0, stat = 0, dof = -1;
  for (size_t i : order) {
    if (expected[i] < 5.0) {
      pool_o += observed[i];
      pool_e += expected[i];
      if (pool_e >= 5.0) {
        stat += sqr(float(pool_o - pool_e)) / pool_e;
        dof += 1;
        pool_o = pool_e = 0;
      }
      continue;
    }
    stat += (observed[i] - expected[i]) * (observed[i] - expected[i]) / expected[i];
    dof += 1;
  }
  if (pool_e > 0) {
    stat += (pool_o - pool_e) * (pool_o - pool_e) / pool_e;
    dof += 1;
  }
  test::Chi2Result r;
  r.statistic = stat;
  r.dof = std::max(1.0, dof);
  r.p_value = test::chi2_survival(stat, r.dof);
  r.significance = 1.0 - std::pow(1.0 - 0.01, 1.0 / tests);
  r.passed = r.p_value > r.significance;
  r.report = "chi2 " + std::to_string(stat) + " dof " + std::to_string(r.dof) + " p " + std::to_string(r.p_value);
  return r;
}

TEST(EnvironmentLight, MappingFollowsSpec) {
  // Top row: straight up; centre column: +z; left and right edges: -z.
  EXPECT_NEAR(EnvironmentLight::uv_to_direction({0.3f, 0.0f}).y, 1.0f, 1e-6f);
  const Vec3 centre = EnvironmentLight::uv_to_direction({0.5f, 0.5f});
  EXPECT_NEAR(centre.z, 1.0f, 1e-6f);
  EXPECT_NEAR(EnvironmentLight::uv_to_direction({0.0f, 0.5f}).z, -1.0f, 1e-6f);
  EXPECT_NEAR(EnvironmentLight::uv_to_direction({0.25f, 0.5f}).x, 1.0f, 1e-6f);
  const Vec2 uv = EnvironmentLight::direction_to_uv(glm::normalize(Vec3(0.3f, -0.4f, 0.5f)));
  EXPECT_NEAR(uv.x, std::atan2(0.3f, -0.5f) / kTwoPi, 1e-6f);
  EXPECT_NEAR(uv.y, std::acos(-0.4f / glm::length(Vec3(0.3f, -0.4f, 0.5f))) / kPi, 1e-6f);
  for (int i = 0; i < 100; ++i) {
    const Vec2 u((i % 10 + 0.5f) / 10, (i / 10 + 0.5f) / 10);
    const Vec2 back = EnvironmentLight::direction_to_uv(EnvironmentLight::uv_to_direction(u));
    EXPECT_NEAR(back.x, u.x, 1e-5f);
    EXPECT_NEAR(back.y, u.y, 1e-5f);
  }
}

TEST(EnvironmentLight, Chi2ConstantAndUniform) {
  const EnvironmentLight constant(Rgb(1.5f));
  const EnvironmentLight map(32, 16, smooth_sky(32, 16));
  test::Chi2Options options;
  options.tests = 3;
  options.sub = 32;
  const auto id = test::identity_map();
  for (const auto& [light, strategy, name] :
       {std::tuple{&constant, LightStrategy::Best, "constant cosine"},
        std::tuple{&constant, LightStrategy::Area, "constant uniform"}, std::tuple{&map, LightStrategy::Area, "map uniform"}}) {
    const auto r = test::light_chi2(*light, kTilted, strategy, no_hit(), id, options);
    EXPECT_TRUE(r.passed) << name << "\n" << r.report;
  }
}

TEST(EnvironmentLight, Chi2SmoothSkyAndOneBrightPixel) {
  const int tests = 3;
  const EnvironmentLight sky(32, 16, smooth_sky(32, 16));
  const auto a = texel_chi2(sky, 32, 16, 200000, tests);
  EXPECT_TRUE(a.passed) << "smooth sky " << a.report;
  // The bright texel near the top, where sin(theta) is small, in a faint
  // background that still gets some samples; then in pure black.
  const EnvironmentLight faint(64, 32, one_pixel(64, 32, 40, 2, 1e4f, 0.05f));
  const auto b = texel_chi2(faint, 64, 32, 200000, tests);
  EXPECT_TRUE(b.passed) << "one pixel, faint background " << b.report;
  const EnvironmentLight black(64, 32, one_pixel(64, 32, 13, 20, 1e3f, 0.0f));
  const auto c = texel_chi2(black, 64, 32, 50000, tests);
  EXPECT_TRUE(c.passed) << "one pixel, black " << c.report;
}

TEST(EnvironmentLight, Chi2RejectsAWrongJacobian) {
  // A pdf missing the 1 / sin(theta) of the lat-long map must fail.
  const EnvironmentLight sky(32, 16, smooth_sky(32, 16));
  struct NoSine final : Light {
    const EnvironmentLight& l;
    explicit NoSine(const EnvironmentLight& e) : l(e) {}
    std::optional<LightSample> sample_li(const ShadingPoint& sp, Vec2 u, LightStrategy s) const override {
      return l.sample_li(sp, u, s);
    }
    float pdf_li(const ShadingPoint& sp, Vec3 wi, const LightHit& h, LightStrategy s) const override {
      return l.pdf_li(sp, wi, h, s) * std::sqrt(wi.x * wi.x + wi.z * wi.z) * (kPi / 2);
    }
    bool is_delta() const override { return false; }
    bool is_environment() const override { return true; }
    float power() const override { return 1.0f; }
    std::string name() const override { return "no-sine"; }
  } wrong(sky);
  EXPECT_FALSE(texel_chi2(wrong, 32, 16, 200000, 1).passed);
}

TEST(EnvironmentLight, SamplePdfMatchesPdfLi) {
  const EnvironmentLight constant(Rgb(1.0f));
  const EnvironmentLight sky(32, 16, smooth_sky(32, 16));
  const EnvironmentLight pixel(64, 32, one_pixel(64, 32, 40, 2, 1e4f, 0.0f));
  for (const EnvironmentLight* light : {&constant, &sky, &pixel}) {
    for (LightStrategy strategy : {LightStrategy::Best, LightStrategy::Area}) {
      EXPECT_GT(test::check_sample_pdf_consistency(*light, kTilted, strategy, no_hit(), 2000, 1e-3f), 1900);
    }
  }
}

TEST(EnvironmentLight, InversePdfAndRadianceIntegral) {
  // E[1/pdf]: 2 pi for the cosine hemisphere, 4 pi for a map (every
  // direction with radiance has a density; the one-pixel map only its texel).
  const EnvironmentLight constant(Rgb(1.0f));
  EXPECT_TRUE(test::t_test(test::inverse_pdf_estimate(constant, kTilted, LightStrategy::Best, 100000), 2 * M_PI).passed);
  EXPECT_TRUE(test::t_test(test::inverse_pdf_estimate(constant, kTilted, LightStrategy::Area, 1000), 4 * M_PI).passed);
  const EnvironmentLight sky(32, 16, smooth_sky(32, 16));
  const auto e = test::inverse_pdf_estimate(sky, kTilted, LightStrategy::Best, 100000);
  EXPECT_TRUE(test::t_test(e, 4 * M_PI).passed) << e.mean;
  // E[L / pdf] = integral of L over the sphere = sum of texel L x solid angle.
  const int w = 64, h = 32, bx = 40, by = 2;
  const EnvironmentLight pixel(w, h, one_pixel(w, h, bx, by, 1e4f, 0.0f));
  const double texel_omega = 2 * M_PI / w * (std::cos(M_PI * by / h) - std::cos(M_PI * (by + 1) / h));
  const auto integral = test::estimate_of(
      [&](size_t i) {
        const uint64_t k = hash_values(uint64_t(i), 9u);
        const auto s = pixel.sample_li(kTilted, {bits_to_unit_float(uint32_t(k)), bits_to_unit_float(uint32_t(k >> 32))},
                                       LightStrategy::Best);
        return s ? double(s->li.x) / s->pdf : 0.0;
      },
      20000);
  const auto t = test::t_test(integral, 1e4 * texel_omega);
  EXPECT_TRUE(t.passed) << t.report;
  EXPECT_NEAR(pixel.mean_radiance().x, 1e4 * texel_omega / (4 * M_PI), 1e-3);
}

TEST(EnvironmentLight, PowerFromSceneBounds) {
  EnvironmentLight constant(Rgb(2.0f));
  constant.set_scene_bounds(Vec3(0.0f), 3.0f);
  EXPECT_NEAR(constant.power(), M_PI * 9.0 * 2.0, 1e-4);
  EXPECT_TRUE(constant.is_constant());
  EXPECT_EQ(constant.constant_radiance(), Rgb(2.0f));
  EXPECT_EQ(constant.le(Vec3(0, -1, 0), LightHit{}), Rgb(2.0f));
}

TEST(EnvironmentLight, ShippedMapsLoadWithTheSpecMapping) {
  const Scene scene = test::scene_from_json(R"({"camera": {}, "lights": [
      {"type": "environment", "file": "envmaps/single_pixel_64x32.exr", "scale": 2}]})");
  ASSERT_EQ(scene.lights.size(), 1u);
  const auto* env = dynamic_cast<const EnvironmentLight*>(scene.lights[0].get());
  ASSERT_NE(env, nullptr);
  EXPECT_FALSE(env->is_constant());
  EXPECT_EQ(env->width(), 64);
  EXPECT_EQ(env->radiance(EnvironmentLight::uv_to_direction({40.5f / 64, 9.5f / 32})), Rgb(2000.0f));
  EXPECT_EQ(env->radiance(EnvironmentLight::uv_to_direction({41.5f / 64, 9.5f / 32})), Rgb(0.0f));
  // The sun of the sky map is 40 degrees up, towards azimuth 60 degrees from +z to +x.
  const Scene sky = test::scene_from_json(R"({"camera": {}, "lights": [
      {"type": "environment", "file": "envmaps/sky_sun_128x64.exr"}]})");
  const auto* s = dynamic_cast<const EnvironmentLight*>(sky.lights[0].get());
  const float e = radians(40.0f), a = radians(60.0f);
  EXPECT_GT(s->radiance(Vec3(std::cos(e) * std::sin(a), std::sin(e), std::cos(e) * std::cos(a))).x, 1000.0f);
  EXPECT_LT(s->radiance(Vec3(0, -1, 0)).x, 1.0f);
}

TEST(EnvironmentLight, CameraRaysThatMissSeeIt) {
  const Scene scene = test::scene_from_json(R"({"camera": {"resolution": [1, 1]},
      "lights": [{"type": "environment", "radiance": [1, 2, 3]}]})");
  RenderOptions options;
  options.spp = 2;
  options.quiet = true;
  options.threads = 1;
  EXPECT_NEAR(test::render_pixel(scene, options, 0, 0, 2).mean, 3.0, 1e-6);
}

TEST(EnvironmentLight, RoundOffNegativesAreClampedToZero) {
  // A texel of -1e-4 next to one of 10 is colour-conversion round-off, as in
  // real photographs: it loads, and it emits nothing.
  const auto dir = std::filesystem::temp_directory_path() / "radiant_env_clamp_test";
  std::filesystem::create_directories(dir);
  Image map(4, 2, {"R", "G", "B"});
  for (int c = 0; c < 3; ++c) map.at(c, 0, 0) = 10.0f;
  map.at(2, 3, 1) = -1e-4f;
  write_image(map, (dir / "round_off.exr").string());
  const Scene scene =
      build_scene(parse_scene_text(R"({"camera": {}, "lights": [{"type": "environment", "file": "round_off.exr"}]})",
                                   "test.json", dir));
  const auto& light = dynamic_cast<const EnvironmentLight&>(*scene.lights[0]);
  const Vec3 d = EnvironmentLight::uv_to_direction({3.5f / 4, 1.5f / 2});
  EXPECT_EQ(light.le(d, LightHit{}), Rgb(0.0f));
}

TEST(EnvironmentLight, BadInput) {
  const auto dir = std::filesystem::temp_directory_path() / "radiant_env_test";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "garbage.exr") << "not an image";
  Image negative(4, 2, {"R", "G", "B"});
  negative.at(1, 2, 1) = -1.0f;
  write_image(negative, (dir / "negative.exr").string());
  Image nan_map(4, 2, {"R", "G", "B"});
  nan_map.at(0, 0, 0) = std::numeric_limits<float>::quiet_NaN();
  write_image(nan_map, (dir / "nan.exr").string());
  const auto fails = [&](const std::string& light, const std::string& needle) {
    try {
      build_scene(parse_scene_text(R"({"camera": {}, "lights": [)" + light + "]}", "test.json", dir));
      ADD_FAILURE() << "no error for " << light;
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(needle), std::string::npos) << what;
      EXPECT_NE(what.find("test.json"), std::string::npos) << what;
    }
  };
  fails(R"({"type": "environment", "file": "missing.exr"})", "lights[0].file");
  fails(R"({"type": "environment", "file": "garbage.exr"})", "lights[0].file");
  fails(R"({"type": "environment", "file": "negative.exr"})", "pixel (2, 1) is negative");
  fails(R"({"type": "environment", "file": "nan.exr"})", "pixel (0, 0)");
  fails(R"({"type": "environment", "file": "negative.exr", "radiance": 1})", "lights[0].radiance");
  fails(R"({"type": "environment", "radiance": 1, "scale": 2})", "lights[0].scale");
  fails(R"({"type": "environment", "radiance": -1})", "lights[0].radiance");
}

}  // namespace
}  // namespace radiant
