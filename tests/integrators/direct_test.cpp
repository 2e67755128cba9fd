// The direct integrator's own machinery: light selection (all, uniform,
// power) with several light and BSDF samples per hit under MIS, and
// unshadowed rendering, where a direction sample must see every emitter
// along its ray and the environment behind them.
#include <gtest/gtest.h>

#include "integrators/estimator_support.h"
#include "support/closed_forms.h"

#include <cmath>

namespace radiant::test {
namespace {

constexpr double kAlpha = 1e-4;
const double kRho = 0.8;

// A sphere light and a quad light above a Lambert receiver at the origin,
// neither occluding the other from it; the expected value is the sum of the
// closed forms.
struct TwoLights {
  glm::dvec3 c{0.9, 1.2, 0.5};
  double R = 0.3, Ls = 6.0;
  std::vector<DVec3> quad = {{-1.0, 0.9, -0.6}, {-1.0, 0.9, 0.2}, {-0.4, 1.3, 0.2}, {-0.4, 1.3, -0.6}};
  double Lq = 2.0;
  double Le = 0.0;  // an optional uniform environment, hidden where the lights are
  std::string json() const {
    const glm::dvec3 eu = quad[1] - quad[0], ev = quad[3] - quad[0];
    const bool facing = glm::dot(glm::cross(eu, ev), -quad[0]) > 0.0;
    std::ostringstream os;
    os.precision(17);
    os << "{" << pixel_camera({-0.4, 1, 0.7}) << R"(, "materials": {"m": {"type": "lambert", "albedo": 0.8}},
      "shapes": [)" << receiver_quad({0, 1, 0}, "m") << R"(], "lights": [
      {"type": "sphere", "center": )" << json_vec(c) << R"(, "radius": )" << R << R"(, "radiance": )" << Ls << R"(},
      {"type": "quad", "corner": )" << json_vec(quad[0]) << R"(, "edge_u": )" << json_vec(facing ? eu : ev)
       << R"(, "edge_v": )" << json_vec(facing ? ev : eu) << R"(, "radiance": )" << Lq << "}";
    if (Le > 0.0) os << R"(, {"type": "environment", "radiance": )" << Le << "}";
    os << "]}";
    return os.str();
  }
  double expected() const {
    const double d = glm::length(c), theta = std::acos(c.y / d);
    // Projected solid angles (E / L) of the two lights; the environment
    // fills the rest of the hemisphere's pi.
    const double ps = sphere_irradiance(1.0, R, d, theta), pq = polygon_irradiance(1.0, quad, DVec3(0.0), DVec3(0, 1, 0));
    return kRho / M_PI * (Ls * ps + Lq * pq + Le * (M_PI - ps - pq));
  }
};

TEST(DirectIntegrator, LightSelectionAndSampleCountsKeepMisUnbiased) {
  for (const double env : {0.0, 0.3}) {
    TwoLights setup;
    setup.Le = env;
    SCOPED_TRACE(env > 0.0 ? "with an environment the lights partly hide" : "two lights");
    const Scene scene = scene_from_json(setup.json());
    const double expected = setup.expected();
    struct Counts {
      int light, bsdf;
    };
    for (LightSelection sel : {LightSelection::All, LightSelection::Uniform, LightSelection::Power}) {
      for (Counts n : {Counts{1, 1}, Counts{3, 2}, Counts{2, 0}, Counts{0, 3}, Counts{1, 4}}) {
        RenderOptions o = estimator_options(Estimator::Mis, 30000, SamplerType::Independent, 9);
        o.light_selection = sel;
        o.light_samples = n.light;
        o.bsdf_samples = n.bsdf;
        const Estimate est = render_estimate(scene, o);
        const TTestResult t = render_t_test(est, expected, kAlpha);
        EXPECT_TRUE(t.passed) << to_string(sel) << " light " << n.light << " bsdf " << n.bsdf << ": " << t.report;
        EXPECT_FALSE(render_t_test(est, expected * 1.1, kAlpha).passed) << to_string(sel);
      }
      // Light sampling alone, two samples per hit.
      for (Estimator e : {Estimator::Light, Estimator::LightArea}) {
        RenderOptions o = estimator_options(e, 30000, SamplerType::Independent, 9);
        o.light_selection = sel;
        o.light_samples = 2;
        const Estimate est = render_estimate(scene, o);
        EXPECT_TRUE(render_t_test(est, expected, kAlpha).passed) << to_string(sel) << " " << to_string(e) << " "
                                                                 << render_t_test(est, expected, kAlpha).report;
      }
    }
  }
}

TEST(DirectIntegrator, WeightsThatIgnoredTheSampleCountsWouldBeRejected) {
  // The same estimate with the light samples' share of MIS taken for one
  // sample (a classic bug) is biased; the test above has the power to see
  // it: with 3 light and 1 BSDF samples, balance weights assuming 1:1 make
  // the light part too small. This checks that the t-test sees a 3% bias.
  const TwoLights setup;
  const Scene scene = scene_from_json(setup.json());
  RenderOptions o = estimator_options(Estimator::Mis, 30000, SamplerType::Independent, 9);
  o.light_samples = 3;
  o.bsdf_samples = 1;
  const Estimate est = render_estimate(scene, o);
  EXPECT_FALSE(render_t_test(est, setup.expected() * 1.03, kAlpha).passed);
  EXPECT_FALSE(render_t_test(est, setup.expected() * 0.97, kAlpha).passed);
}

TEST(DirectIntegrator, UnshadowedDirectionSamplesSeeEveryEmitterAndTheEnvironment) {
  // From the receiver, an opaque quad blocks part of a quad light, and the
  // quad light itself hides a sphere light behind it and part of a uniform
  // environment. Without shadows every light counts in full.
  const std::vector<DVec3> light = {{-0.5, 1.0, -0.5}, {-0.5, 1.0, 0.5}, {0.5, 1.0, 0.5}, {0.5, 1.0, -0.5}};
  const glm::dvec3 c(0.1, 2.0, 0.0);
  const double R = 0.4, Ls = 5.0, Lq = 2.0, Le = 0.5;
  const std::string json = "{" + pixel_camera({-1, 0.25, 0.3}) + R"(,
    "materials": {"m": {"type": "lambert", "albedo": 0.8}},
    "shapes": [)" + receiver_quad({0, 1, 0}, "m") + R"(,
      {"type": "quad", "corner": [-0.4, 0.5, -0.4], "edge_u": [0, 0, 0.8], "edge_v": [0.45, 0, 0], "material": "m"}],
    "lights": [
      {"type": "quad", "corner": [-0.5, 1.0, -0.5], "edge_u": [1, 0, 0], "edge_v": [0, 0, 1], "radiance": 2},
      {"type": "sphere", "center": [0.1, 2.0, 0.0], "radius": 0.4, "radiance": 5},
      {"type": "environment", "radiance": 0.5}]})";
  const Scene scene = scene_from_json(json);
  const double d = glm::length(c), theta = std::acos(c.y / d);
  const double expected = kRho * Le + kRho / M_PI *
                                          (polygon_irradiance(Lq, light, DVec3(0.0), DVec3(0, 1, 0)) +
                                           sphere_irradiance(Ls, R, d, theta));
  for (Estimator e : kUnbiasedEstimators) {
    const int spp = (e == Estimator::Light || e == Estimator::Mis) ? 30000 : 90000;
    RenderOptions o = estimator_options(e, spp, SamplerType::Independent, 4);
    o.shadows = false;
    const Estimate off = render_estimate(scene, o);
    EXPECT_TRUE(render_t_test(off, expected, kAlpha).passed)
        << to_string(e) << " " << render_t_test(off, expected, kAlpha).report;
    EXPECT_FALSE(render_t_test(off, expected * 1.1, kAlpha).passed) << to_string(e);
    // With shadows the occluder and the quad light's back matter.
    o.shadows = true;
    const Estimate on = render_estimate(scene, o);
    EXPECT_LT(on.mean, 0.9 * expected) << to_string(e);
  }
}

TEST(DirectIntegrator, CameraRaysSeeLightsAndTheEnvironment) {
  // Zero variance: a quad light's front, a sphere light, the environment
  // where nothing is hit, and black from a quad light's back.
  const std::string lights = R"("lights": [
      {"type": "quad", "corner": [-1, -1, 0], "edge_u": [2, 0, 0], "edge_v": [0, 2, 0], "radiance": 3.5},
      {"type": "sphere", "center": [0, 0, -8], "radius": 2, "radiance": 1.25},
      {"type": "environment", "radiance": 0.75}])";
  const auto pixel = [&](const std::string& camera, const std::string& ls) {
    return render_estimate(scene_from_json("{" + camera + ", " + ls + "}"),
                        estimator_options(Estimator::Mis, 16, SamplerType::Sobol, 1));
  };
  const std::string quad_only = R"("lights": [
      {"type": "quad", "corner": [-1, -1, 0], "edge_u": [2, 0, 0], "edge_v": [0, 2, 0], "radiance": 3.5},
      {"type": "environment", "radiance": 0.75}])";
  const auto ortho = [](glm::dvec3 pos, glm::dvec3 at) {
    return R"("camera": {"type": "orthographic", "position": )" + json_vec(pos) + R"(, "look_at": )" + json_vec(at) +
           R"(, "height": 0.01, "resolution": [1, 1]})";
  };
  EXPECT_NEAR(pixel(ortho({0, 0, 3}, {0, 0, 0}), quad_only).mean, 3.5, 3.5e-6);
  EXPECT_NEAR(pixel(ortho({0, 0, -3}, {0, 0, 0}), quad_only).mean, 0.0, 1e-7);
  EXPECT_NEAR(pixel(ortho({0, 3, 3}, {0, 3, 0}), quad_only).mean, 0.75, 1e-6);
  EXPECT_NEAR(pixel(ortho({0, 0, 9}, {0, 0, 0}), lights).mean, 3.5, 3.5e-6);
  EXPECT_NEAR(pixel(ortho({0, 7, 9}, {0, 7, 0}), lights).mean, 0.75, 1e-6);
  EXPECT_NEAR(pixel(ortho({9, 0.5, -8}, {0, 0.5, -8}), lights).mean, 1.25, 1.25e-6);
}

}  // namespace
}  // namespace radiant::test
