// Every unbiased estimator against closed forms through a 1x1-pixel camera
// (t-test with the measured standard error, independent sampler, fixed
// seeds): sphere lights above and straddling the horizon (Snyder 1996), quad
// and triangle lights (Lambert's formula, clipped to the horizon), uniform
// environments on Lambert and normalized Phong, an upper-half environment on
// a tilted plane. Each case also shows that a 10% wrong answer is rejected.
#include <radiant/image_io.h>

#include <gtest/gtest.h>

#include "integrators/estimator_support.h"
#include "support/closed_forms.h"

#include <cmath>
#include <fstream>

namespace radiant::test {
namespace {

constexpr double kAlpha = 1e-4;  // per t-test; ~60 t-tests in this file
const double kRho = 0.8;

double deg(double d) { return d * M_PI / 180.0; }

std::string lambert_scene(const std::string& lights, glm::dvec3 normal = {0, 1, 0},
                          glm::dvec3 view = {-0.6, 1, 0.25}) {
  return "{" + pixel_camera(view) + R"(, "materials": {"m": {"type": "lambert", "albedo": 0.8}}, "shapes": [)" +
         receiver_quad(normal, "m") + R"(], "lights": [)" + lights + "]}";
}

// Renders with every unbiased estimator and t-tests against `expected`;
// spp per estimator scaled from `spp`.
void check_all_estimators(const std::string& json, double expected, int spp, const std::string& what,
                          int light_factor = 1, double detectable = 0.1) {
  SCOPED_TRACE(what);
  const Scene scene = scene_from_json(json);
  for (Estimator e : kUnbiasedEstimators) {
    // The hemisphere estimators need more samples for small lights.
    int n = (e == Estimator::Uniform || e == Estimator::Cosine || e == Estimator::Bsdf) ? 3 * spp : spp;
    if (e == Estimator::Light || e == Estimator::LightArea) n *= light_factor;
    const Estimate est = render_estimate(scene, estimator_options(e, n, SamplerType::Independent, 3));
    const TTestResult t = render_t_test(est, expected, kAlpha);
    EXPECT_TRUE(t.passed) << to_string(e) << ": " << t.report;
    std::printf("  %-28s %-10s mean %.6f expected %.6f rel.stderr %.2e\n", what.c_str(), to_string(e).c_str(),
                est.mean, expected, est.stderr_ / expected);
    // The test has the power to see a 10% error (or `detectable`).
    EXPECT_FALSE(render_t_test(est, expected * (1.0 + detectable), kAlpha).passed)
        << to_string(e) << " cannot see a " << detectable << " relative error";
  }
}

std::string sphere_light(glm::dvec3 c, double r, double L) {
  std::ostringstream os;
  os << R"({"type": "sphere", "center": )" << json_vec(c) << R"(, "radius": )" << r << R"(, "radiance": )" << L
     << "}";
  return os.str();
}

TEST(EstimatorClosedForm, SphereLightAboveTheHorizon) {
  const double d = 2.0, R = 0.6, theta = deg(40), L = 3.0;
  const glm::dvec3 c(d * std::sin(theta), d * std::cos(theta), 0.0);
  const double expected = kRho / M_PI * sphere_irradiance(L, R, d, theta);
  check_all_estimators(lambert_scene(sphere_light(c, R, L)), expected, 40000, "sphere above horizon");
}

TEST(EstimatorClosedForm, SphereLightStraddlingTheHorizon) {
  const double d = 2.0, R = 1.0, theta = deg(100), L = 3.0;
  const glm::dvec3 c(d * std::sin(theta), d * std::cos(theta), 0.2);
  const double dist = glm::length(c), th = std::acos(c.y / dist);
  const double expected = kRho / M_PI * sphere_irradiance(L, R, dist, th);
  check_all_estimators(lambert_scene(sphere_light(c, R, L)), expected, 80000, "sphere straddling horizon");
}

// A parallelogram light whose emitting side faces the origin.
std::string quad_light(glm::dvec3 corner, glm::dvec3 eu, glm::dvec3 ev, double L) {
  if (glm::dot(glm::cross(eu, ev), -corner) < 0.0) std::swap(eu, ev);
  std::ostringstream os;
  os << R"({"type": "quad", "corner": )" << json_vec(corner) << R"(, "edge_u": )" << json_vec(eu)
     << R"(, "edge_v": )" << json_vec(ev) << R"(, "radiance": )" << L << "}";
  return os.str();
}

TEST(EstimatorClosedForm, QuadLightAboveAndStraddlingTheHorizon) {
  const double L = 4.0;
  struct Case {
    glm::dvec3 corner, eu, ev;
    const char* what;
  };
  const Case cases[] = {
      {{0.3, 0.8, -0.4}, {0.7, 0.1, 0.0}, {0.0, 0.2, 0.9}, "tilted quad above horizon"},
      {{0.5, -0.4, -0.5}, {0.0, 0.0, 1.0}, {0.2, 1.2, 0.0}, "quad straddling horizon"},
      {{-0.6, 0.9, -0.3}, {1.0, 0.0, 0.0}, {0.4, 0.0, 0.6}, "non-rectangular quad"},
  };
  for (const Case& q : cases) {
    const std::vector<DVec3> poly = {q.corner, q.corner + q.eu, q.corner + q.eu + q.ev, q.corner + q.ev};
    const double expected = kRho / M_PI * polygon_irradiance(L, poly, DVec3(0.0), DVec3(0, 1, 0));
    check_all_estimators(lambert_scene(quad_light(q.corner, q.eu, q.ev, L)), expected, 40000, q.what);
  }
}

TEST(EstimatorClosedForm, TriangleMeshLightStraddlingTheHorizon) {
  // Two separate triangles in one OBJ: one above the horizon, one crossing
  // it; both emit towards the origin.
  const std::vector<DVec3> t1 = {{0.2, 0.9, -0.5}, {0.9, 0.7, 0.1}, {-0.1, 1.0, 0.6}};
  const std::vector<DVec3> t2 = {{-0.8, -0.3, 0.2}, {-0.5, 0.8, 0.7}, {-0.6, 0.6, -0.7}};
  const auto facing = [](std::vector<DVec3> t) {
    if (glm::dot(glm::cross(t[1] - t[0], t[2] - t[0]), -t[0]) < 0.0) std::swap(t[1], t[2]);
    return t;
  };
  const auto a = facing(t1), b = facing(t2);
  const auto dir = test_temp_dir("mesh_light");
  {
    std::ofstream obj(dir / "tris.obj");
    obj.precision(17);
    for (const auto& t : {a, b})
      for (const DVec3& v : t) obj << "v " << v.x << " " << v.y << " " << v.z << "\n";
    obj << "f 1 2 3\nf 4 5 6\n";
  }
  const double L = 2.5;
  const double expected = kRho / M_PI *
                          (polygon_irradiance(L, a, DVec3(0.0), DVec3(0, 1, 0)) +
                           polygon_irradiance(L, b, DVec3(0.0), DVec3(0, 1, 0)));
  const std::string light =
      R"({"type": "mesh", "file": ")" + (dir / "tris.obj").string() + R"(", "radiance": 2.5})";
  check_all_estimators(lambert_scene(light), expected, 40000, "triangle mesh light");
}

TEST(EstimatorClosedForm, QuadAndTriangleLightsOnPhongAgainstArvoMoments) {
  // Glossy reflection of polygon lights: the reference is the analytic
  // estimator (Arvo 1995's axial and double-axis moments, the polygon clipped
  // to the horizon and to the lobe's half-space), an implementation
  // independent of every sampling routine.
  const std::string material =
      R"({"type": "phong", "diffuse": 0.25, "specular": 0.6, "exponent": 20, "variant": "normalized"})";
  const auto dir = test_temp_dir("phong_polygons");
  {
    std::ofstream obj(dir / "tri.obj");
    obj << "v 0.9 0.2 -0.6\nv 1.1 1.3 -0.2\nv 0.7 -0.4 0.7\nf 1 3 2\n";
  }
  const std::pair<std::string, std::string> lights[] = {
      {"quad light on phong", quad_light({0.5, 0.3, -0.6}, {0.2, 0.9, 0.0}, {0.0, 0.0, 1.0}, 4.0)},
      {"triangle light on phong", R"({"type": "mesh", "file": ")" + (dir / "tri.obj").string() + R"(", "radiance": 3})"},
  };
  for (const auto& [what, light] : lights) {
    // The viewer near the mirror direction of the light.
    const std::string json = "{" + pixel_camera({-1.0, 0.8, 0.1}) + R"(, "materials": {"m": )" + material +
                             R"(}, "shapes": [)" + receiver_quad({0, 1, 0}, "m") + R"(], "lights": [)" + light + "]}";
    const Scene scene = scene_from_json(json);
    const Estimate reference = render_estimate(scene, estimator_options(Estimator::Analytic, 4));
    ASSERT_GT(reference.mean, 0.05);
    check_all_estimators(json, reference.mean, 40000, what);
  }
}

TEST(EstimatorClosedForm, UniformEnvironmentOnLambert) {
  // rho L; cosine, bsdf, light (cosine-weighted for a constant environment)
  // and mis have zero variance here and must match to 1e-5.
  const double L = 1.5;
  const Scene scene = scene_from_json(lambert_scene(R"({"type": "environment", "radiance": 1.5})"));
  for (Estimator e : kUnbiasedEstimators) {
    const Estimate est = render_estimate(scene, estimator_options(e, 40000, SamplerType::Independent, 3));
    EXPECT_TRUE(render_t_test(est, kRho * L, kAlpha).passed) << to_string(e) << " " << est.mean << " +- " << est.stderr_;
    EXPECT_FALSE(render_t_test(est, kRho * L * 1.1, kAlpha).passed) << to_string(e);
    if (e == Estimator::Cosine || e == Estimator::Bsdf) EXPECT_LT(est.stderr_, 1e-7) << to_string(e);
  }
}

TEST(EstimatorClosedForm, UniformEnvironmentOnNormalizedPhong) {
  for (const auto [p, view_deg] : {std::pair{10, 60.0}, std::pair{40, 30.0}}) {
    const double t = deg(view_deg);
    const glm::dvec3 view(-std::sin(t), std::cos(t), 0.0);
    std::ostringstream json;
    json << "{" << pixel_camera(view) << R"(, "materials": {"m": {"type": "phong", "diffuse": 0, "specular": 1,
          "exponent": )" << p << R"(, "variant": "normalized"}}, "shapes": [)" << receiver_quad({0, 1, 0}, "m")
         << R"(], "lights": [{"type": "environment", "radiance": 2}]})";
    const double expected = 2.0 * normalized_phong_albedo(p, t);
    // Light sampling of a constant environment is cosine-weighted: poor for
    // a narrow lobe, so it gets more samples.
    check_all_estimators(json.str(), expected, 40000, "phong p " + std::to_string(p) + " furnace", 4);
  }
}

TEST(EstimatorClosedForm, UpperHalfEnvironmentOnATiltedPlane) {
  // A latitude-longitude map lit (L = 1) above the horizon, black below.
  const auto dir = test_temp_dir("upper_half");
  Image map(64, 32, {"R", "G", "B"});
  for (int c = 0; c < 3; ++c)
    for (int y = 0; y < 32; ++y)
      for (int x = 0; x < 64; ++x) map.at(c, x, y) = y < 16 ? 1.0f : 0.0f;
  write_image(map, (dir / "upper.exr").string());
  for (double tilt : {30.0, 70.0, 120.0}) {
    const double t = deg(tilt);
    const glm::dvec3 n(std::sin(t), std::cos(t), 0.0);
    const glm::dvec3 view = n + glm::dvec3(0.0, 0.0, 0.4);
    const std::string json = "{" + pixel_camera(view) +
                             R"(, "materials": {"m": {"type": "lambert", "albedo": 0.8}}, "shapes": [)" +
                             receiver_quad(n, "m") + R"(], "lights": [{"type": "environment", "file": ")" +
                             (dir / "upper.exr").string() + R"(", "scale": 1.25}]})";
    const double expected = kRho / M_PI * upper_half_environment_irradiance(1.25, t);
    check_all_estimators(json, expected, 40000, "upper half env, tilt " + std::to_string(int(tilt)));
  }
}

TEST(EstimatorClosedForm, OneBrightTexelEnvironment) {
  // A 16 x 8 latitude-longitude map, black but for texel (5, 2) of radiance
  // 50: the irradiance is L times the integral of max(0, n.d) over the
  // texel's solid angle (SPEC.md mapping: theta = pi v, phi = 2 pi u,
  // d = (sin theta sin phi, cos theta, -sin theta cos phi)), by quadrature.
  const int W = 16, H = 8, tx = 5, ty = 2;
  const double L = 50.0;
  const auto dir = test_temp_dir("one_texel");
  Image map(W, H, {"R", "G", "B"});
  for (int c = 0; c < 3; ++c) map.at(c, tx, ty) = float(L);
  write_image(map, (dir / "texel.exr").string());
  const glm::dvec3 n(std::sin(deg(20)), std::cos(deg(20)), 0.0);
  double e = 0.0;
  const int m = 400;
  const double t0 = M_PI * ty / H, t1 = M_PI * (ty + 1) / H, p0 = 2 * M_PI * tx / W, p1 = 2 * M_PI * (tx + 1) / W;
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j) {
      const double t = t0 + (t1 - t0) * (i + 0.5) / m, p = p0 + (p1 - p0) * (j + 0.5) / m;
      const glm::dvec3 d(std::sin(t) * std::sin(p), std::cos(t), -std::sin(t) * std::cos(p));
      e += std::max(0.0, glm::dot(n, d)) * std::sin(t);
    }
  e *= L * (t1 - t0) * (p1 - p0) / (double(m) * m);
  const std::string json = "{" + pixel_camera(n + glm::dvec3(-0.3, 0.0, -0.5)) +
                           R"(, "materials": {"m": {"type": "lambert", "albedo": 0.8}}, "shapes": [)" +
                           receiver_quad(n, "m") + R"(], "lights": [{"type": "environment", "file": ")" +
                           (dir / "texel.exr").string() + R"("}]})";
  // light-area samples the environment uniformly over the sphere: more samples.
  check_all_estimators(json, kRho / M_PI * e, 40000, "one bright texel", 8);
}

TEST(EstimatorClosedForm, SobolAndStratifiedMisRunsMatchTheSphereClosedForm) {
  // The default sampler: its per-pixel standard error overestimates the true
  // error of a stratified estimate, so the test is conservative; the error
  // itself is far below the independent sampler's. (The light sits off the
  // xy plane: Frame::from_normal flips across z = 0, and a cone axis on that
  // plane would decorrelate the light samples of neighbouring shading
  // points within the pixel's footprint, which costs the QMC rate.)
  const double d = 2.0, R = 0.6, theta = deg(40), L = 3.0, phi = deg(30);
  const glm::dvec3 c(d * std::sin(theta) * std::cos(phi), d * std::cos(theta), d * std::sin(theta) * std::sin(phi));
  const double expected = kRho / M_PI * sphere_irradiance(L, R, d, theta);
  const Scene scene = scene_from_json(lambert_scene(sphere_light(c, R, L)));
  const Estimate s = render_estimate(scene, estimator_options(Estimator::Mis, 4096, SamplerType::Sobol, 3));
  const Estimate i = render_estimate(scene, estimator_options(Estimator::Mis, 4096, SamplerType::Independent, 3));
  EXPECT_TRUE(render_t_test(s, expected, kAlpha).passed) << render_t_test(s, expected, kAlpha).report;
  std::printf("  sobol |error| %.3e, independent |error| %.3e, independent stderr %.3e\n",
              std::abs(s.mean - expected), std::abs(i.mean - expected), i.stderr_);
  EXPECT_LT(std::abs(s.mean - expected), 0.25 * i.stderr_);
  // Stratified (64 x 64 jittered strata) also passes and also beats
  // independent sampling.
  const Estimate j = render_estimate(scene, estimator_options(Estimator::Mis, 4096, SamplerType::Stratified, 3));
  EXPECT_TRUE(render_t_test(j, expected, kAlpha).passed) << render_t_test(j, expected, kAlpha).report;
  std::printf("  stratified |error| %.3e\n", std::abs(j.mean - expected));
  EXPECT_LT(std::abs(j.mean - expected), 0.5 * i.stderr_);
}

// The same closed forms with 25 times the samples, able to see a 3% error
// (5% for the horizon-straddling sphere, where cosine sampling is weakest)
// with every estimator; CTest label "slow" (radiant_tests --gtest_filter=*Slow*).
TEST(EstimatorClosedFormSlow, TightSphereAndQuadCases) {
  const double d = 2.0, L = 3.0;
  const glm::dvec3 c1(d * std::sin(deg(40)), d * std::cos(deg(40)), 0.3);
  const double d1 = glm::length(c1), t1 = std::acos(c1.y / d1);
  check_all_estimators(lambert_scene(sphere_light(c1, 0.6, L)), kRho / M_PI * sphere_irradiance(L, 0.6, d1, t1),
                       1000000, "slow sphere above horizon", 1, 0.03);
  const glm::dvec3 c2(d * std::sin(deg(100)), d * std::cos(deg(100)), 0.2);
  const double d2 = glm::length(c2), t2 = std::acos(c2.y / d2);
  check_all_estimators(lambert_scene(sphere_light(c2, 1.0, L)), kRho / M_PI * sphere_irradiance(L, 1.0, d2, t2),
                       1000000, "slow sphere straddling", 1, 0.05);
  const DVec3 corner(0.5, -0.4, -0.5), eu(0.0, 0.0, 1.0), ev(0.2, 1.2, 0.3);
  const std::vector<DVec3> poly = {corner, corner + eu, corner + eu + ev, corner + ev};
  check_all_estimators(lambert_scene(quad_light(corner, eu, ev, 4.0)),
                       kRho / M_PI * polygon_irradiance(4.0, poly, DVec3(0.0), DVec3(0, 1, 0)), 1000000,
                       "slow parallelogram straddling", 1, 0.03);
}

}  // namespace
}  // namespace radiant::test
