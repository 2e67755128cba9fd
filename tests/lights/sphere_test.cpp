#include "lights/sphere.h"

#include <radiant/error.h>
#include <radiant/hash.h>

#include "lights/light_test_support.h"
#include "support/scene_support.h"

#include <gtest/gtest.h>

namespace radiant {
namespace {

// Receivers: near (theta_max 42 deg), far (2.9 deg), grazing (the sphere
// straddles the receiver's horizon) and a sphere 1e-4 of its distance.
struct Case {
  const char* name;
  Vec3 center;
  float radius;
  ShadingPoint sp;
};

std::vector<Case> cases() {
  return {
      {"near", Vec3(0.0f), 1.0f, {Vec3(0, 0, 1.5f), Vec3(0, 0, -1), Vec3(0, 0, -1)}},
      {"far", Vec3(1, 2, 3), 1.0f, {Vec3(1, 2, 23), Vec3(0, 0, -1), Vec3(0, 0, -1)}},
      {"grazing", Vec3(0.0f), 1.0f, {Vec3(0.3f, -1.05f, 2.0f), Vec3(0, 1, 0), Vec3(0, 1, 0)}},
      {"tiny", Vec3(0, 1, 0), 1e-4f, {Vec3(0.6f, 1.0f, 0.8f), Vec3(0, 1, 0), Vec3(0, 1, 0)}},
  };
}

double theta_max(const Case& c) {
  return std::asin(double(c.radius) / glm::length(Vec3d(c.center) - Vec3d(c.sp.p)));
}

// 2 pi (1 - cos theta_max) in double, by the small-angle form.
double cone_solid_angle(const Case& c) {
  const double s = std::sin(theta_max(c));
  return 2.0 * M_PI * s * s / (1.0 + std::sqrt(1.0 - s * s));
}

// Area sampling of a sphere 1e-4 of its distance is ill-conditioned in
// float: a float direction cannot pin down the point it reaches near the
// silhouette, so the ray-cast hits the tests compare with are off there (Best
// is the strategy for such spheres). Its E[1/pdf] is still checked.
bool area_is_testable(const Case& c) { return c.radius > 1e-3f * glm::length(c.center - c.sp.p); }

test::HitFunction hit_of(const Case& c) {
  return [c](Vec3 o, Vec3 d) { return test::hit_sphere(c.center, c.radius, o, d); };
}

TEST(SphereLight, Chi2EveryStrategyAndReceiver) {
  test::Chi2Options options;
  options.tests = 7;
  options.sub = 32;
  for (const Case& c : cases()) {
    const SphereLight light(c.center, c.radius, Rgb(1.0f));
    // Over the visible cap, spread on the sphere: both densities are smooth there.
    const auto map = test::sphere_cap_map(c.center, c.radius, c.sp.p);
    for (LightStrategy strategy : {LightStrategy::Best, LightStrategy::Area}) {
      if (strategy == LightStrategy::Area && !area_is_testable(c)) continue;
      const auto r = test::light_chi2(light, c.sp, strategy, hit_of(c), map, options);
      EXPECT_TRUE(r.passed) << c.name << " strategy " << int(strategy) << "\n" << r.report;
    }
  }
}

TEST(SphereLight, Chi2RejectsAWrongPdf) {
  // The same test with the Area strategy's samples judged by the cone pdf
  // must fail: the test can tell the two densities apart.
  const Case c = cases()[0];
  const SphereLight light(c.center, c.radius, Rgb(1.0f));
  const test::AreaSamplesBestPdf mixed(light);
  test::Chi2Options options;
  options.sub = 32;
  const auto map = test::sphere_cap_map(c.center, c.radius, c.sp.p);
  EXPECT_FALSE(test::light_chi2(mixed, c.sp, LightStrategy::Best, hit_of(c), map, options).passed);
}

TEST(SphereLight, SamplePdfMatchesPdfLi) {
  for (const Case& c : cases()) {
    const SphereLight light(c.center, c.radius, Rgb(1.0f));
    for (LightStrategy strategy : {LightStrategy::Best, LightStrategy::Area}) {
      // Near the silhouette the area pdf dist^2 / cos is ill-conditioned in
      // float (a float direction cannot pin down the point on a sphere 1e-4
      // of its distance): allow an absolute error in 1/pdf of 2e-2 of the
      // solid angle there.
      if (strategy == LightStrategy::Area && !area_is_testable(c)) continue;
      SCOPED_TRACE(c.name);
      const float floor = strategy == LightStrategy::Area ? float(2e-2 * cone_solid_angle(c)) : 0.0f;
      const int ok = test::check_sample_pdf_consistency(light, c.sp, strategy, hit_of(c), 2000, 2e-3f, floor);
      EXPECT_GT(ok, 1990);
    }
  }
}

TEST(SphereLight, InversePdfIsTheSolidAngle) {
  for (const Case& c : cases()) {
    const SphereLight light(c.center, c.radius, Rgb(1.0f));
    const double omega = cone_solid_angle(c);
    // Best is uniform in solid angle: zero variance, exact to 1e-5.
    const auto best = test::inverse_pdf_estimate(light, c.sp, LightStrategy::Best, 1000);
    const auto tb = test::t_test(best, omega);
    EXPECT_TRUE(tb.passed) << c.name << " best: " << tb.report;
    const auto area = test::inverse_pdf_estimate(light, c.sp, LightStrategy::Area, 100000);
    const auto ta = test::t_test(area, omega);
    EXPECT_TRUE(ta.passed) << c.name << " area: " << ta.report;
    EXPECT_GT(area.stderr_, 0.0);
  }
}

TEST(SphereLight, TinySphereNeedsTheSmallAngleForm) {
  // 1 - cos(theta_max) in float by the naive form is 0 for r / d = 1e-4: a
  // light built on it would return an infinite pdf. The light does not.
  const Case c = cases()[3];
  const float sin2 = sqr(c.radius) / glm::dot(c.center - c.sp.p, c.center - c.sp.p);
  EXPECT_EQ(1.0f - std::sqrt(1.0f - sin2), 0.0f);
  const SphereLight light(c.center, c.radius, Rgb(1.0f));
  const auto s = light.sample_li(c.sp, Vec2(0.3f, 0.6f), LightStrategy::Best);
  ASSERT_TRUE(s);
  EXPECT_NEAR(1.0 / s->pdf, cone_solid_angle(c), 1e-5 * cone_solid_angle(c));
  EXPECT_NEAR(s->dist, 1.0f - 1e-4f, 2e-5f);
}

// E = integral of L max(0, cos) over the light, estimated with n samples.
test::Estimate irradiance(const SphereLight& light, const ShadingPoint& sp, LightStrategy strategy, int n) {
  return test::estimate_of(
      [&](size_t i) {
        const uint64_t k = hash_values(uint64_t(i), 31u);
        const Vec2 u(bits_to_unit_float(uint32_t(k)), bits_to_unit_float(uint32_t(k >> 32)));
        const auto s = light.sample_li(sp, u, strategy);
        return s ? double(s->li.x) * std::max(0.0f, glm::dot(s->wi, sp.n)) / s->pdf : 0.0;
      },
      size_t(n));
}

TEST(SphereLight, IrradianceMatchesSnyderAcrossTheHorizon) {
  // CLOSED_FORMS.md: R 1, d 2, L 1, theta from the normal to the centre.
  const std::pair<float, double> table[] = {
      {0.0f, M_PI / 4}, {75.0f, 0.221201}, {90.0f, 0.0905861}, {100.0f, 0.0354490}, {110.0f, 0.00675307}};
  for (const auto& [theta, expected] : table) {
    const float t = radians(theta);
    const SphereLight light(2.0f * Vec3(std::sin(t), std::cos(t), 0.0f), 1.0f, Rgb(1.0f));
    for (LightStrategy strategy : {LightStrategy::Best, LightStrategy::Area}) {
      const auto r = test::t_test(irradiance(light, {Vec3(0.0f), Vec3(0, 1, 0), Vec3(0, 1, 0)}, strategy, 100000),
                                  expected);
      EXPECT_TRUE(r.passed) << theta << " deg, strategy " << int(strategy) << ": " << r.report;
    }
  }
}

TEST(SphereLight, ShrinkingSphereOfFixedIntensityIsAPointLight) {
  // Fully above the horizon E = pi L sin^2(s) cos(theta) = I cos(theta) / d^2
  // for every radius: the estimate matches the point light at every r and
  // its spread falls with r (zero variance in the limit).
  const float intensity = 3.0f, theta = radians(30.0f);
  const ShadingPoint sp{Vec3(0.0f), Vec3(0, 1, 0), Vec3(0, 1, 0)};
  const Vec3 centre(std::sin(theta), std::cos(theta), 0.0f);
  double previous = kInfinity;
  for (float r : {0.3f, 0.1f, 0.01f, 1e-3f, 1e-4f}) {
    const SphereLight light(centre, r, Rgb(intensity / (kPi * r * r)));
    const auto e = irradiance(light, sp, LightStrategy::Best, 20000);
    const double expected = intensity * std::cos(theta);
    if (e.stderr_ > 1e-6 * expected) {
      const auto t = test::t_test(e, expected);
      EXPECT_TRUE(t.passed) << "r " << r << ": " << t.report;
    } else {
      EXPECT_NEAR(e.mean, expected, 1e-4 * expected) << "r " << r;
    }
    EXPECT_LT(e.stderr_, previous) << "r " << r;
    previous = e.stderr_;
  }
  EXPECT_LT(previous, 1e-5 * intensity);
}

TEST(SphereLight, NothingFromInsideOrOnTheSphere) {
  const SphereLight light(Vec3(0.0f), 1.0f, Rgb(1.0f));
  for (Vec3 p : {Vec3(0.0f), Vec3(0.3f, -0.2f, 0.5f), Vec3(1, 0, 0), Vec3(0, 0.6f, 0.8f)}) {
    const ShadingPoint sp{p, Vec3(0, 1, 0), Vec3(0, 1, 0)};
    for (LightStrategy strategy : {LightStrategy::Best, LightStrategy::Area}) {
      for (int i = 0; i < 16; ++i) {
        EXPECT_FALSE(light.sample_li(sp, Vec2(i / 16.0f, 0.37f), strategy));
      }
      const auto h = test::hit_sphere(Vec3(0.0f), 1.0f, p + Vec3(0, 0, -1e-3f), Vec3(0, 0, 1));
      ASSERT_TRUE(h);
      EXPECT_EQ(light.pdf_li(sp, Vec3(0, 0, 1), *h, strategy), 0.0f);
    }
  }
}

TEST(SphereLight, EmitsOutwardsOnly) {
  const SphereLight light(Vec3(0.0f), 1.0f, Rgb(2, 3, 4));
  const auto outside = test::hit_sphere(Vec3(0.0f), 1.0f, Vec3(0, 0, 5), Vec3(0, 0, -1));
  ASSERT_TRUE(outside);
  EXPECT_EQ(light.le(Vec3(0, 0, -1), *outside), Rgb(2, 3, 4));
  const auto inside = test::hit_sphere(Vec3(0.0f), 1.0f, Vec3(0.0f), Vec3(0, 0, 1));
  ASSERT_TRUE(inside);
  EXPECT_EQ(light.le(Vec3(0, 0, 1), *inside), Rgb(0.0f));
  EXPECT_NEAR(light.power(), 4.0 * M_PI * M_PI * luminance(Rgb(2, 3, 4)), 1e-3);
}

const char* kSphereScene = R"({
  "camera": {"position": [0, 0, 5], "look_at": [0, 0, 0], "fov_y": 2, "resolution": [1, 1]},
  "lights": [{"type": "sphere", "center": [0, 0, 0], "radius": 0.5, "intensity": [1, 2, 3]}]
})";

TEST(SphereLight, FromSceneWithIntensityAndSeenByTheCamera) {
  const Scene scene = test::scene_from_json(kSphereScene);
  ASSERT_EQ(scene.lights.size(), 1u);
  const auto* light = dynamic_cast<const SphereLight*>(scene.lights[0].get());
  ASSERT_NE(light, nullptr);
  EXPECT_NEAR(light->radiance().y, 2.0f / (kPi * 0.25f), 1e-5f);
  RenderOptions options;
  options.spp = 4;
  options.quiet = true;
  options.threads = 1;
  const auto e = test::render_pixel(scene, options, 0, 0, 1);
  EXPECT_NEAR(e.mean, 2.0 / (M_PI * 0.25), 1e-4);
}

TEST(SphereLight, BadInput) {
  const auto fails = [](const std::string& light, const std::string& needle) {
    const std::string json = R"({"camera": {}, "lights": [)" + light + "]}";
    try {
      test::scene_from_json(json);
      ADD_FAILURE() << "no error for " << light;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  fails(R"({"type": "sphere", "center": [0, 0, 0], "radius": 0})", "lights[0].radius");
  fails(R"({"type": "sphere", "center": [0, 0, 0], "radius": -1})", "lights[0].radius");
  fails(R"({"type": "sphere", "center": [0, 0, 0], "radius": 1, "radiance": 1, "intensity": 1})",
        "lights[0].intensity");
  fails(R"({"type": "sphere", "center": [0, 0, 0], "radius": 1, "radiance": -1})", "lights[0].radiance");
}

}  // namespace
}  // namespace radiant
