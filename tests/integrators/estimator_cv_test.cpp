// The closed-form control variates (--estimator cv) and the per-light choice
// of --estimator auto, against references computed here by quadrature (not
// by src/integrators/analytic*.cpp): a receiver fully lit, fully shadowed and
// in penumbra under quad, triangle-mesh and sphere lights, with an opaque
// half-plane as the occluder, for Lambert and normalized Phong. t-tests use
// the measured standard error (independent sampler, fixed seeds) and show
// their power to see a 1% error; exact cases must match to float precision.
#include <radiant/image_io.h>

#include <gtest/gtest.h>

#include "integrators/control_variates.h"
#include "integrators/cv_receiver.h"
#include "integrators/estimator_support.h"
#include "support/closed_forms.h"

#include <cmath>
#include <fstream>
#include <functional>

namespace radiant::test {
namespace {

constexpr double kAlpha = 1e-4;
using namespace cv_receiver;


// Renders with cv and auto, checks against `expected`: exact where the
// estimate has no spread, otherwise a t-test that can see a 1% error.
void check_cv(const std::string& json, double expected, int spp, const std::string& what) {
  SCOPED_TRACE(what);
  const Scene scene = scene_from_json(json);
  for (Estimator e : {Estimator::Cv, Estimator::Auto}) {
    const Estimate est = render_estimate(scene, estimator_options(e, spp, SamplerType::Independent, 5));
    std::printf("  %-34s %-4s mean %.7f expected %.7f rel.stderr %.2e\n", what.c_str(), to_string(e).c_str(),
                est.mean, expected, est.stderr_ / std::max(expected, 1e-30));
    if (expected == 0.0) {
      EXPECT_EQ(est.mean, 0.0) << to_string(e);
      EXPECT_EQ(est.stderr_, 0.0) << to_string(e);
      continue;
    }
    const TTestResult t = render_t_test(est, expected, kAlpha);
    EXPECT_TRUE(t.passed) << to_string(e) << ": " << t.report;
    EXPECT_FALSE(render_t_test(est, expected * 1.01, kAlpha).passed) << to_string(e) << " cannot see a 1% error";
    EXPECT_FALSE(render_t_test(est, expected * 0.99, kAlpha).passed) << to_string(e) << " cannot see a 1% error";
  }
}

void check_light(const std::string& light, const std::function<double(const Integrand&, double)>& reference,
                 const Material& m, const std::string& what, std::initializer_list<Occlusion> cases) {
  for (const Occlusion& o : cases) {
    const double expected = reference(m.f_cos, o.x0);
    check_cv(scene_json(m, light, o.x0), expected, o.x0 == kPenumbra.x0 ? 240000 : 2000, what + ", " + o.what);
  }
}
double sphere_at_default(const Integrand& g, double x0) { return sphere_reference(g, x0); }

// Fully lit and fully shadowed receivers are exact (fast); the penumbra's
// t-tests need 240000 samples each and carry "Slow" in their name.
TEST(EstimatorCv, QuadAndMeshLightsLitAndShadowedAreExact) {
  // The quadrature itself against Lambert's formula (unoccluded).
  const std::vector<DVec3> rect = {{kXa, 1, kZa}, {kXb, 1, kZa}, {kXb, 1, kZb}, {kXa, 1, kZb}};
  EXPECT_NEAR(rectangle_reference(lambert().f_cos, kLit.x0),
              0.8 / M_PI * polygon_irradiance(kL, rect, DVec3(0.0), DVec3(0, 1, 0)), 1e-6);
  for (const auto& [light, name] : {std::pair{quad_light(), "quad"}, std::pair{mesh_light(), "mesh"}}) {
    check_light(light, rectangle_reference, lambert(), std::string(name) + ", lambert", {kLit, kShadowed});
    check_light(light, rectangle_reference, phong(), std::string(name) + ", phong", {kLit, kShadowed});
  }
}

TEST(EstimatorCv, SphereLightLitAndShadowedAreExact) {
  const double d = glm::length(kCentre);
  EXPECT_NEAR(sphere_reference(lambert().f_cos, kLit.x0),
              0.8 / M_PI * sphere_irradiance(kL, kRadius, d, std::acos(kCentre.y / d)), 2e-6);
  check_light(sphere_light(), sphere_at_default, lambert(), "sphere, lambert", {kLit, kShadowed});
}

TEST(EstimatorCvSlow, PenumbraUnderQuadMeshAndSphereLights) {
  for (const auto& [light, name] : {std::pair{quad_light(), "quad"}, std::pair{mesh_light(), "mesh"}}) {
    check_light(light, rectangle_reference, lambert(), std::string(name) + ", lambert", {kPenumbra});
    check_light(light, rectangle_reference, phong(), std::string(name) + ", phong", {kPenumbra});
  }
  check_light(sphere_light(), sphere_at_default, lambert(), "sphere, lambert", {kPenumbra});
}

// Phong under a sphere light has no closed form: that light falls back to
// mis, which has variance even where the receiver is fully lit.
TEST(EstimatorCv, SpherePhongFallsBackToMisWhenLit) {
  const Scene scene = scene_from_json(scene_json(phong(), sphere_light(), kLit.x0));
  const double expected = sphere_reference(phong().f_cos, kLit.x0);
  const Estimate est = render_estimate(scene, estimator_options(Estimator::Auto, 20000, SamplerType::Independent, 5));
  EXPECT_TRUE(render_t_test(est, expected, kAlpha).passed) << est.mean << " vs " << expected;
  EXPECT_FALSE(render_t_test(est, expected * 1.03, kAlpha).passed) << "no power";
  EXPECT_FALSE(render_t_test(est, expected * 0.97, kAlpha).passed) << "no power";
}
TEST(EstimatorCvSlow, SpherePhongFallsBackToMis) {
  for (const Occlusion& o : {kLit, kPenumbra}) {
    check_cv(scene_json(phong(), sphere_light(), o.x0), sphere_reference(phong().f_cos, o.x0),
             o.x0 == kPenumbra.x0 ? 300000 : 60000, std::string("sphere, phong (mis fallback), ") + o.what);
  }
}

// One hit, three lights: the quad light by control variate, the sphere light
// (Phong: no closed form) by mis, the point light exactly.
void check_mixed_lights(std::initializer_list<LightSelection> selections, int spp, double detectable) {
  const Material m = phong();
  const DVec3 point(-0.3, 0.8, 0.4), centre(-0.5, 1.2, 0.3);  // neither in the other lights' way
  const double r2 = glm::dot(point, point);
  const double point_part = 0.7 * m.f_cos(point / std::sqrt(r2)) / r2;  // intensity 0.7; not occluded
  ASSERT_FALSE(blocked(point, kPenumbra.x0));
  const double expected = rectangle_reference(m.f_cos, kPenumbra.x0) + sphere_reference(m.f_cos, kPenumbra.x0, centre) +
                          point_part;
  const std::string lights = quad_light() + ", " + sphere_light(centre) + R"(, {"type": "point", "position": )" +
                             json_vec(point) + R"(, "intensity": 0.7})";
  const Scene scene = scene_from_json(scene_json(m, lights, kPenumbra.x0));
  for (LightSelection sel : selections) {
    RenderOptions o = estimator_options(Estimator::Auto, spp, SamplerType::Independent, 11);
    o.light_selection = sel;
    const Estimate est = render_estimate(scene, o);
    std::printf("  mixed lights, %-7s mean %.7f expected %.7f rel.stderr %.2e\n", to_string(sel).c_str(), est.mean,
                expected, est.stderr_ / expected);
    const TTestResult t = render_t_test(est, expected, kAlpha);
    EXPECT_TRUE(t.passed) << to_string(sel) << ": " << t.report;
    EXPECT_FALSE(render_t_test(est, expected * (1.0 + detectable), kAlpha).passed) << to_string(sel) << ": no power";
    EXPECT_FALSE(render_t_test(est, expected * (1.0 - detectable), kAlpha).passed) << to_string(sel) << ": no power";
  }
}

TEST(EstimatorCv, MixedLightsFallBackPerLight) { check_mixed_lights({LightSelection::All}, 20000, 0.03); }
TEST(EstimatorCvSlow, MixedLightsFallBackPerLightUnderEverySelection) {
  check_mixed_lights({LightSelection::All, LightSelection::Uniform, LightSelection::Power}, 200000, 0.01);
}

// Zero variance where the closed form is exact and nothing occludes: every
// sample is U, which the analytic estimator computes alone.
TEST(EstimatorCv, FullyLitPixelHasNoVarianceAndEqualsTheAnalyticEstimator) {
  const auto env_only = [](const Material& m) {
    return "{" + point_camera() + R"(, "materials": {"m": )" + m.json + R"(}, "shapes": [)" +
           receiver_quad({0, 1, 0}, "m") + R"(], "lights": [{"type": "environment", "radiance": 0.6}]})";
  };
  // auto leaves an environment on a glossy material to mis (measured: light
  // sampling matches the lobe badly there), so that case is cv's alone.
  const std::vector<Estimator> both = {Estimator::Cv, Estimator::Auto}, cv_only = {Estimator::Cv};
  const struct {
    std::string json;
    const char* what;
    std::vector<Estimator> estimators;
  } cases[] = {{scene_json(lambert(), quad_light(), kLit.x0), "quad, lambert", both},
               {scene_json(phong(), quad_light(), kLit.x0), "quad, phong", both},
               {scene_json(lambert(), mesh_light(), kLit.x0), "mesh, lambert", both},
               {scene_json(phong(), mesh_light(), kLit.x0), "mesh, phong", both},
               {scene_json(lambert(), sphere_light(), kLit.x0), "sphere, lambert", both},
               {env_only(lambert()), "constant environment, lambert", both},
               {env_only(phong()), "constant environment, phong", cv_only}};
  for (const auto& c : cases) {
    SCOPED_TRACE(c.what);
    const Scene scene = scene_from_json(c.json);
    const Estimate analytic = render_estimate(scene, estimator_options(Estimator::Analytic, 1));
    for (SamplerType s : {SamplerType::Sobol, SamplerType::Independent}) {
      for (Estimator e : c.estimators) {
        const Estimate est = render_estimate(scene, estimator_options(e, 64, s, 2));
        EXPECT_LE(est.stderr_, 1e-6 * analytic.mean) << to_string(e) << " " << to_string(s);
        EXPECT_NEAR(est.mean, analytic.mean, 1e-6 * analytic.mean) << to_string(e) << " " << to_string(s);
      }
    }
  }
  // ... and auto's environment on Phong is mis's, sample for sample.
  const Scene glossy = scene_from_json(env_only(phong()));
  const Estimate a = render_estimate(glossy, estimator_options(Estimator::Auto, 64, SamplerType::Sobol, 2));
  const Estimate m = render_estimate(glossy, estimator_options(Estimator::Mis, 64, SamplerType::Sobol, 2));
  EXPECT_EQ(a.mean, m.mean);
  EXPECT_GT(a.stderr_, 0.0);
}

// The rule for the control variate's samples: n = 2 x light_samples per
// covered light and camera sample under auto as under cv (measured: a larger
// n under auto lost on two of three scenes, docs/estimators.md), while mis's
// lights keep light_samples. On a penumbra pixel under a quad light, where
// only the control variate samples, auto at light_samples k is cv at k sample
// for sample (the two differ only for environments) and not auto at 2k; under
// a sphere light on Phong (no closed form) auto is mis at the same
// light_samples. The header states n.
TEST(EstimatorCv, AutoTakesTwoControlVariateSamplesPerLightSample) {
  const Scene quad = scene_from_json(scene_json(lambert(), quad_light(), kPenumbra.x0));
  struct Pixel {
    double mean, stderr_;
    std::string header;
  };
  const auto pixel = [](const Scene& scene, Estimator e, int light_samples) {
    RenderOptions o = estimator_options(e, 64, SamplerType::Independent, 3);
    o.light_samples = light_samples;
    const Image image = render(scene, o, {"stderr"});
    return Pixel{image.at(0, 0, 0), image.at(image.channel("stderr.R"), 0, 0), image.metadata.at("light_estimators")};
  };
  for (int k : {1, 3}) {
    SCOPED_TRACE("light_samples " + std::to_string(k));
    const Pixel a = pixel(quad, Estimator::Auto, k), c = pixel(quad, Estimator::Cv, k);
    ASSERT_GT(a.stderr_, 0.0) << "not a penumbra pixel";
    EXPECT_EQ(a.mean, c.mean);
    EXPECT_EQ(a.stderr_, c.stderr_);
    EXPECT_NE(a.mean, pixel(quad, Estimator::Auto, 2 * k).mean);
    // One light that can widen: the default rule (auto) is adaptive.
    const std::string n = "n = " + std::to_string(2 * k) + ", " + std::to_string(16 * k) + " in penumbra";
    EXPECT_EQ(a.header, "lights[0] quad: cv (" + n + ") where the material has a closed form, else mis");
    EXPECT_EQ(c.header, a.header);
  }
  const Scene sphere = scene_from_json(scene_json(phong(), sphere_light(), kPenumbra.x0));
  const Pixel a = pixel(sphere, Estimator::Auto, 1), m = pixel(sphere, Estimator::Mis, 1);
  EXPECT_EQ(a.mean, m.mean) << "mis's lights under auto keep light_samples";
  EXPECT_EQ(a.stderr_, m.stderr_);
  EXPECT_EQ(a.header, "lights[0] sphere: cv (n = 2, 16 in penumbra) where the material has a closed form, else mis");
}

TEST(EstimatorCv, AutoIsTheDefaultAndTheHeaderNamesEachLightsMethod) {
  EXPECT_EQ(RenderOptions{}.estimator, Estimator::Auto);
  EXPECT_EQ(parse_estimator("cv"), Estimator::Cv);
  EXPECT_EQ(to_string(Estimator::Auto), "auto");
  const std::string lights = quad_light() +
                             R"(, {"type": "point", "position": [0, 1, 0], "intensity": 1}, {"type": "environment", "radiance": 1})";
  const Scene scene = scene_from_json(scene_json(lambert(), lights, kLit.x0));
  RenderOptions o = estimator_options(Estimator::Auto, 1);
  const Image image = render(scene, o, {});
  EXPECT_EQ(image.metadata.at("estimator"), "auto");
  // One light that can take the wide n (the quad; environments never do):
  // the default rule resolves to adaptive, and the header says so.
  EXPECT_EQ(RenderOptions{}.cv_samples, CvSamples::Auto);
  EXPECT_EQ(image.metadata.at("cv_samples"), "adaptive");
  EXPECT_EQ(image.metadata.at("light_estimators"),
            "lights[0] quad: cv (n = 2, 16 in penumbra) where the material has a closed form, else mis; "
            "lights[1] point: exact; lights[2] environment: cv (n = 2) on lambert, else mis");
  o.estimator = Estimator::Cv;
  EXPECT_EQ(render(scene, o, {}).metadata.at("light_estimators"),
            "lights[0] quad: cv (n = 2, 16 in penumbra) where the material has a closed form, else mis; "
            "lights[1] point: exact; lights[2] environment: cv (n = 2) where the material has a closed form, else mis");
  o.cv_samples = CvSamples::Fixed;
  const Image fixed = render(scene, o, {});
  EXPECT_EQ(fixed.metadata.at("cv_samples"), "fixed");
  EXPECT_EQ(fixed.metadata.at("light_estimators"),
            "lights[0] quad: cv (n = 2) where the material has a closed form, else mis; lights[1] point: exact; "
            "lights[2] environment: cv (n = 2) where the material has a closed form, else mis");
  o.cv_samples = CvSamples::Auto;
  o.estimator = Estimator::Mis;
  EXPECT_EQ(render(scene, o, {}).metadata.at("light_estimators"),
            "lights[0] quad: mis; lights[1] point: exact; lights[2] environment: mis");
}

}  // namespace
}  // namespace radiant::test

namespace radiant::test {
namespace {

// The default scene (at 24x24) under auto and under mis at 4096 spp each,
// independent sampler: per-pixel z-scores of the difference and a t-test of
// the image mean that can see a 1% error.
TEST(EstimatorCvSlow, AutoAgreesWithMisOnTheDefaultScene) {
  std::ifstream in(std::string(RADIANT_SOURCE_DIR) + "/scenes/default.json");
  std::string json((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string from = R"("resolution": [384, 384])";
  ASSERT_NE(json.find(from), std::string::npos);
  json.replace(json.find(from), from.size(), R"("resolution": [24, 24])");
  const Scene scene = scene_from_json(json);
  const auto image = [&](Estimator e) { return render(scene, estimator_options(e, 4096, SamplerType::Independent, 8), {"stderr"}); };
  const Image a = image(Estimator::Auto), m = image(Estimator::Mis);
  const int se = a.channel("stderr.R");
  double diff = 0.0, var = 0.0, total = 0.0;
  int compared = 0, outliers = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      const double d = double(a.at(0, x, y)) - m.at(0, x, y);
      const double v = double(a.at(se, x, y)) * a.at(se, x, y) + double(m.at(se, x, y)) * m.at(se, x, y);
      diff += d;
      var += v;
      total += m.at(0, x, y);
      if (v > 0.0) {
        ++compared;
        if (std::abs(d) > 4.5 * std::sqrt(v)) ++outliers;
      }
    }
  const double z = diff / std::sqrt(var), z_1pc = (diff + 0.01 * total) / std::sqrt(var);
  std::printf("  default scene: image mean difference z %.2f (a 1%% error would be z %.1f); %d of %d pixels beyond 4.5 sigma\n",
              z, z_1pc, outliers, compared);
  EXPECT_LT(std::abs(z), 4.0);
  EXPECT_GT(std::abs(z_1pc), 4.0);
  EXPECT_LE(outliers, 1);
  EXPECT_GT(compared, a.width * a.height / 2);
}

// auto leaves Phong lobes sharper than kAutoMaxPhongExponent to mis (their
// closed forms cost time in proportion to the exponent); cv keeps them.
TEST(EstimatorCv, AutoLeavesSharpPhongLobesToMis) {
  const auto scene_with = [](int exponent) {
    return scene_from_json(R"({"camera": {"position": [0, 1, 2], "look_at": [0, 0, 0], "fov_y": 40, "resolution": [4, 4]},
      "materials": {"m": {"type": "phong", "diffuse": 0.2, "specular": 0.5, "exponent": )" + std::to_string(exponent) + R"(}},
      "shapes": [{"type": "quad", "corner": [-1, 0, -1], "edge_u": [0, 0, 2], "edge_v": [2, 0, 0], "material": "m"}],
      "lights": [{"type": "quad", "corner": [-0.4, 1, -0.4], "edge_u": [0.8, 0, 0], "edge_v": [0, 0, 0.8], "radiance": 4}]})");
  };
  const Scene at_limit = scene_with(kAutoMaxPhongExponent), sharper = scene_with(kAutoMaxPhongExponent + 1);
  EXPECT_TRUE(ControlVariates::applies(*at_limit.lights[0], *at_limit.bsdfs[0], Estimator::Auto));
  EXPECT_FALSE(ControlVariates::applies(*sharper.lights[0], *sharper.bsdfs[0], Estimator::Auto));
  EXPECT_TRUE(ControlVariates::applies(*sharper.lights[0], *sharper.bsdfs[0], Estimator::Cv));
  RenderOptions o = estimator_options(Estimator::Auto, 1);
  EXPECT_EQ(render(sharper, o, {}).metadata.at("light_estimators"), "lights[0] quad: mis");
}

}  // namespace
}  // namespace radiant::test
