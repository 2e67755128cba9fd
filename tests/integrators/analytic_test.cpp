// The analytic estimator: its closed forms against CLOSED_FORMS.md's worked
// values and against brute-force quadrature over the emitter's area, and the
// whole integrator against Monte Carlo renders (t-test).
#include "integrators/analytic.h"

#include <radiant/error.h>
#include <radiant/render.h>

#include "support/scene_support.h"
#include "support/stats.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <numbers>

namespace radiant {
namespace {

using analytic::Vec3d;
constexpr double kPiD = std::numbers::pi;

double deg(double d) { return d * kPiD / 180.0; }

// Midpoint quadrature over the parallelogram corner + s eu + t ev (relative
// to the receiver at the origin) of g(u) cos' / r^2 dA, i.e. of g over the
// solid angle the emitter subtends.
double area_quadrature(Vec3d corner, Vec3d eu, Vec3d ev, const std::function<double(Vec3d)>& g, int n = 600) {
  const Vec3d nl = glm::normalize(glm::cross(eu, ev));
  const double area = glm::length(glm::cross(eu, ev));
  double sum = 0.0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const Vec3d p = corner + (i + 0.5) / n * eu + (j + 0.5) / n * ev;
      const double r2 = glm::dot(p, p);
      const Vec3d u = p / std::sqrt(r2);
      sum += g(u) * std::abs(glm::dot(nl, u)) / r2;
    }
  return sum * area / (double(n) * n);
}

std::vector<Vec3d> quad(Vec3d c, Vec3d eu, Vec3d ev) { return {c, c + eu, c + eu + ev, c + ev}; }

TEST(AnalyticClosedForm, SphereMatchesWorkedValues) {
  // R 1, d 2 (CLOSED_FORMS.md): E / L at theta = 0, 75, 90, 100, 110 degrees.
  const double expected[][2] = {{0, kPiD / 4}, {75, 0.221201}, {90, 0.0905861}, {100, 0.0354490}, {110, 0.00675307}};
  for (const auto& [theta, e] : expected) {
    EXPECT_NEAR(analytic::sphere_irradiance(0.5, std::cos(deg(theta))), e, 2e-6 * std::max(1.0, e)) << theta;
  }
  EXPECT_EQ(analytic::sphere_irradiance(0.5, std::cos(deg(121))), 0.0);
  // Continuity at both ends of the straddling range (s = 30 degrees).
  EXPECT_NEAR(analytic::sphere_irradiance(0.5, std::cos(deg(60 - 1e-6))),
              analytic::sphere_irradiance(0.5, std::cos(deg(60 + 1e-6))), 1e-6);
  EXPECT_NEAR(analytic::sphere_irradiance(0.5, std::cos(deg(120 - 1e-6))), 0.0, 1e-9);
}

TEST(AnalyticClosedForm, UnitSquareAboveReceiver) {
  const Vec3d n(0, 0, 1);
  const double expected[][2] = {{1.0, 0.752275}, {0.5, 1.740840}, {2.0, 0.230837}};
  for (const auto& [h, e] : expected) {
    const auto poly = quad(Vec3d(-0.5, -0.5, h), Vec3d(1, 0, 0), Vec3d(0, 1, 0));
    EXPECT_NEAR(analytic::polygon_irradiance(poly, n), e, 1e-6) << h;
    // Either winding gives the same answer.
    const std::vector<Vec3d> reversed(poly.rbegin(), poly.rend());
    EXPECT_NEAR(analytic::polygon_irradiance(reversed, n), e, 1e-6) << h;
    // tau^1(n) is the same quantity.
    EXPECT_NEAR(analytic::axial_moment(poly, n, 1), e, 1e-6) << h;
  }
}

TEST(AnalyticClosedForm, StraddlingQuadIsClippedToTheHorizon) {
  // A vertical quad crossing the receiver's tangent plane, oblique receiver.
  const Vec3d n = glm::normalize(Vec3d(0.3, 0.1, 1.0));
  const Vec3d c(-0.7, 1.2, -0.8), eu(1.5, 0.2, 0.0), ev(0.0, 0.3, 1.9);
  const double reference =
      area_quadrature(c, eu, ev, [&](Vec3d u) { return std::max(0.0, glm::dot(n, u)); }, 1200);
  const double clipped = analytic::polygon_irradiance(quad(c, eu, ev), n);
  EXPECT_NEAR(clipped, reference, 2e-5 * reference);
  // The unclipped (signed) Lambert formula is measurably wrong here: the
  // comparison above would reject it.
  const double unclipped = analytic::axial_moment(quad(c, eu, ev), n, 1);
  EXPECT_GT(std::abs(unclipped - reference), 100 * 2e-5 * reference);
}

TEST(AnalyticClosedForm, AxialAndDoubleAxisMomentsMatchQuadrature) {
  const Vec3d c(-0.4, -0.3, 1.0), eu(0.9, 0.1, 0.2), ev(-0.1, 0.8, 0.3);
  const Vec3d w = glm::normalize(Vec3d(0.1, 0.2, 1.0)), v = glm::normalize(Vec3d(-0.3, 0.1, 1.0));
  const auto poly = quad(c, eu, ev);
  for (int m : {0, 1, 2, 5, 20, 101}) {
    const double tau_ref = area_quadrature(c, eu, ev, [&](Vec3d u) { return std::pow(glm::dot(w, u), m); });
    EXPECT_NEAR(analytic::axial_moment(poly, w, m), tau_ref, 1e-5 * tau_ref) << "tau^" << m;
    const double dbl_ref =
        area_quadrature(c, eu, ev, [&](Vec3d u) { return std::pow(glm::dot(w, u), m) * glm::dot(v, u); });
    EXPECT_NEAR(analytic::double_axis_moment(poly, w, v, m), dbl_ref, 1e-5 * dbl_ref) << "double axis " << m;
  }
}

TEST(AnalyticClosedForm, SharpLobeMomentStaysFinite) {
  // Exponent 2000: the recurrences must neither overflow nor go negative.
  const auto poly = quad(Vec3d(-0.05, -0.05, 1.0), Vec3d(0.1, 0, 0), Vec3d(0, 0.1, 0));
  const Vec3d w(0, 0, 1);
  const double tau = analytic::double_axis_moment(poly, w, w, 2000);
  const double ref = area_quadrature(Vec3d(-0.05, -0.05, 1.0), Vec3d(0.1, 0, 0), Vec3d(0, 0.1, 0),
                                     [&](Vec3d u) { return std::pow(glm::dot(w, u), 2001); }, 1000);
  ASSERT_TRUE(std::isfinite(tau));
  EXPECT_NEAR(tau, ref, 1e-4 * ref);
}

// Past order 128 a lobe that meets no edge of the polygon is taken whole or
// not at all, without the recurrence (analytic_polygon.cpp). Checked where
// the answer is known without it: a lobe deep inside a polygon gives the whole
// lobe, 2 pi / (m + 1) (what lies beyond 60 degrees is below 2^-200 here);
// a lobe far outside gives 0; a lobe whose axis lies on a straight edge gives
// half of it (that edge has no decay, so the recurrence runs in full there).
TEST(AnalyticClosedForm, SharpLobeMomentsMatchTheirLimits) {
  const double h = std::tan(deg(60));
  const auto wide = quad(Vec3d(-h, -h, 1.0), Vec3d(2 * h, 0, 0), Vec3d(0, 2 * h, 0));  // 60+ degrees each way
  const auto half = quad(Vec3d(0, -h, 1.0), Vec3d(h, 0, 0), Vec3d(0, 2 * h, 0));       // x >= 0
  const auto far = quad(Vec3d(2, -0.5, 1.0), Vec3d(1, 0, 0), Vec3d(0, 1, 0));          // beyond 60 degrees
  const Vec3d w(0, 0, 1);
  for (int m : {300, 1001, 10000, 100000}) {
    const double lobe = 2 * kPiD / (m + 1);
    EXPECT_NEAR(analytic::axial_moment(wide, w, m) / lobe, 1.0, 1e-12) << m;
    EXPECT_NEAR(analytic::double_axis_moment(wide, w, w, m) / (2 * kPiD / (m + 2)), 1.0, 1e-12) << m;
    EXPECT_NEAR(analytic::axial_moment(half, w, m) / lobe, 0.5, 1e-9) << m;
    EXPECT_NEAR(analytic::axial_moment(far, w, m) / lobe, 0.0, 1e-12) << m;
    EXPECT_NEAR(analytic::double_axis_moment(far, w, w, m) / lobe, 0.0, 1e-12) << m;
    // The lune about a mirror direction 40 degrees from the normal holds the
    // whole lobe (its edge, the horizon, is 50 degrees away).
    EXPECT_NEAR(analytic::lune_moment(std::cos(deg(40)), m) / lobe, 1.0, 1e-12) << m;
  }
}

// Sharp moments against quadrature where the lobe is taken whole (its axis
// 0.46 rad from the nearest edge; the integrand vanishes at the quad's
// edges, so the midpoint rule is accurate far beyond 1e-9) and where an edge
// crosses the lobe (the recurrence runs in full; there the midpoint rule is
// second order, about 5e-6 with these cells).
TEST(AnalyticClosedForm, SharpMomentsMatchQuadrature) {
  const Vec3d w = glm::normalize(Vec3d(0.02, -0.03, 1.0)), v = glm::normalize(Vec3d(0.3, 0.1, 1.0));
  struct Case {
    Vec3d c, eu, ev;
    double tolerance;
  };
  for (const Case& q : {Case{Vec3d(-0.5, -0.5, 1.0), Vec3d(1, 0, 0), Vec3d(0, 1, 0), 1e-9},
                        Case{Vec3d(0.0, -0.5, 1.0), Vec3d(0.5, 0, 0.1), Vec3d(0, 1, 0), 2e-5}}) {
    const auto poly = quad(q.c, q.eu, q.ev);
    for (int m : {1000, 2001}) {
      const double tau_ref =
          area_quadrature(q.c, q.eu, q.ev, [&](Vec3d u) { return std::pow(glm::dot(w, u), m); }, 1500);
      EXPECT_NEAR(analytic::axial_moment(poly, w, m), tau_ref, q.tolerance * tau_ref) << "tau^" << m << " " << q.c.x;
      const double dbl_ref = area_quadrature(
          q.c, q.eu, q.ev, [&](Vec3d u) { return std::pow(glm::dot(w, u), m) * glm::dot(v, u); }, 1500);
      EXPECT_NEAR(analytic::double_axis_moment(poly, w, v, m), dbl_ref, q.tolerance * dbl_ref)
          << "double axis " << m << " " << q.c.x;
    }
  }
}

TEST(AnalyticClosedForm, NormalizedPhongAlbedoWorkedValues) {
  EXPECT_NEAR(analytic::normalized_phong_albedo(std::cos(deg(30)), 1), 0.880843, 1e-6);
  EXPECT_NEAR(analytic::normalized_phong_albedo(std::cos(deg(60)), 1), 0.608998, 1e-6);
  EXPECT_NEAR(analytic::normalized_phong_albedo(std::cos(deg(30)), 10), 0.866029, 1e-6);
  EXPECT_NEAR(analytic::normalized_phong_albedo(std::cos(deg(60)), 10), 0.504736, 1e-6);
  EXPECT_NEAR(analytic::normalized_phong_albedo(std::cos(deg(85)), 10), 0.171275, 1e-6);
  // M_0 is the lune's solid angle.
  EXPECT_NEAR(analytic::lune_moment(std::cos(deg(40)), 0), 2 * (kPiD - deg(40)), 1e-12);
}

// A 1x1-pixel orthographic camera looking straight down at the floor point
// (0, 0, 0), tiny footprint: the pixel is one receiver.
std::string receiver_scene(const std::string& material, const std::string& lights, double view_deg = 30) {
  const double v = deg(view_deg);
  const std::string pos = "[" + std::to_string(2 * std::sin(v)) + ", " + std::to_string(2 * std::cos(v)) + ", 0]";
  return R"({"camera": {"type": "orthographic", "position": )" + pos +
         R"(, "look_at": [0, 0, 0], "height": 1e-6, "resolution": [1, 1]},
    "materials": {"m": )" + material + R"(},
    "shapes": [{"type": "quad", "corner": [-5, 0, -5], "edge_u": [0, 0, 10], "edge_v": [10, 0, 0], "material": "m"}],
    "lights": [)" + lights + "]}";
}

// Renders the pixel with the analytic and a Monte Carlo estimator; nullopt
// when the scene's light type does not exist in this build.
struct PixelPair {
  double analytic;
  test::Estimate mc;
};
std::optional<PixelPair> render_both(const std::string& json, Estimator mc, int spp) {
  std::optional<Scene> scene;
  try {
    scene.emplace(test::scene_from_json(json));
  } catch (const InputError& e) {
    if (std::string(e.what()).find("unknown light type") != std::string::npos) return std::nullopt;
    throw;
  }
  RenderOptions o;
  o.estimator = Estimator::Analytic;
  o.spp = 1;
  o.shadows = false;
  o.threads = 1;
  const Image a = render(*scene, o, {});
  o.estimator = mc;
  o.spp = spp;
  o.sampler = SamplerType::Independent;
  o.seed = 11;
  return PixelPair{a.at(0, 0, 0), test::render_pixel(*scene, o)};
}

TEST(AnalyticIntegrator, PointLightOnLambertIsExact) {
  // rho 0.8, I 10, r 2, 30 degrees from the normal -> 0.551329.
  const std::string light = R"({"type": "point", "position": [1, 1.7320508076, 0], "intensity": 10})";
  const auto r = render_both(receiver_scene(R"({"type": "lambert", "albedo": 0.8})", light), Estimator::Mis, 4);
  ASSERT_TRUE(r);
  EXPECT_NEAR(r->analytic, 0.551329, 1e-5 * 0.551329);
}

TEST(AnalyticIntegrator, MatchesMonteCarloForQuadAndSphereLights) {
  struct Case {
    const char* what;
    std::string material, light;
  };
  const std::vector<Case> cases = {
      {"quad on lambert", R"({"type": "lambert", "albedo": 0.7})",
       R"({"type": "quad", "corner": [-0.6, 1.0, -0.4], "edge_u": [1.1, 0.2, 0], "edge_v": [0, 0, 0.9], "radiance": 3})"},
      {"quad straddling the horizon", R"({"type": "lambert", "albedo": 0.7})",
       R"({"type": "quad", "corner": [0.8, -0.5, -0.5], "edge_u": [0, 0, 1], "edge_v": [0, 1.2, 0], "radiance": 3})"},
      {"quad on normalized phong", R"({"type": "phong", "diffuse": 0.2, "specular": 0.5, "exponent": 12})",
       R"({"type": "quad", "corner": [-1.6, 0.6, -0.4], "edge_u": [0.6, 0.9, 0], "edge_v": [0, 0, 0.8], "radiance": 4})"},
      {"quad on classic phong", R"({"type": "phong", "diffuse": 0.1, "specular": 0.3, "exponent": 5, "variant": "classic"})",
       R"({"type": "quad", "corner": [-1.6, 0.6, -0.4], "edge_u": [0.6, 0.9, 0], "edge_v": [0, 0, 0.8], "radiance": 4})"},
      {"sphere on lambert", R"({"type": "lambert", "albedo": 0.6})",
       R"({"type": "sphere", "center": [0.5, 1.2, 0.3], "radius": 0.3, "radiance": 5})"},
      {"sphere straddling the horizon", R"({"type": "lambert", "albedo": 0.6})",
       R"({"type": "sphere", "center": [1.5, 0.1, 0.0], "radius": 0.4, "radiance": 5})"},
      {"constant environment on phong", R"({"type": "phong", "diffuse": 0.3, "specular": 0.4, "exponent": 8, "variant": "modified"})",
       R"({"type": "environment", "radiance": 0.7})"},
  };
  int ran = 0;
  for (const Case& c : cases) {
    const auto r = render_both(receiver_scene(c.material, c.light), Estimator::Mis, 20000);
    if (!r) continue;
    ++ran;
    const test::TTestResult t = test::t_test(r->mc, r->analytic);
    EXPECT_TRUE(t.passed) << c.what << ": " << t.report;
    EXPECT_GT(r->analytic, 0.0) << c.what;
    RecordProperty(c.what, std::to_string(r->analytic) + " mc " + std::to_string(r->mc.mean) + " +- " +
                               std::to_string(r->mc.stderr_));
    // A 5% error in the closed form would be rejected.
    EXPECT_FALSE(test::t_test(r->mc, 1.05 * r->analytic).passed) << c.what;
  }
  if (ran == 0) GTEST_SKIP() << "no extended light types in this build yet";
}

TEST(AnalyticIntegrator, MatchesMonteCarloForTriangleMeshLights) {
  // Two tilted triangles facing the receiver, written to
  // an OBJ file, on Lambert and on modified Phong.
  const auto dir = std::filesystem::temp_directory_path() / ("radiant_analytic_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto obj = dir / "panel.obj";
  std::ofstream(obj) << "v -0.6 1.0 -0.5\nv 0.5 1.1 -0.4\nv -0.2 0.9 0.6\n"
                        "v 0.6 1.3 0.2\nv 1.2 1.2 0.9\nv 0.7 1.4 1.0\n"
                        "f 1 2 3\nf 4 5 6\n";
  const std::string light = R"({"type": "mesh", "file": ")" + obj.string() + R"(", "radiance": 2.5})";
  int ran = 0;
  for (const char* material :
       {R"({"type": "lambert", "albedo": 0.7})",
        R"({"type": "phong", "diffuse": 0.2, "specular": 0.4, "exponent": 3, "variant": "modified"})"}) {
    const auto r = render_both(receiver_scene(material, light), Estimator::Mis, 20000);
    if (!r) continue;
    ++ran;
    EXPECT_GT(r->analytic, 0.0) << material;
    const test::TTestResult t = test::t_test(r->mc, r->analytic);
    EXPECT_TRUE(t.passed) << material << ": " << t.report;
    EXPECT_FALSE(test::t_test(r->mc, 1.05 * r->analytic).passed) << material;
  }
  std::filesystem::remove_all(dir);
  if (ran == 0) GTEST_SKIP() << "no mesh lights in this build yet";
}

TEST(AnalyticIntegrator, NamesWhatHasNoClosedForm) {
  // Blinn-Phong under a quad light, Phong under a sphere light, Phong past
  // kMaxExponent (its recurrence would take 2^31 steps a hit, and overflow).
  const std::pair<std::string, std::string> cases[] = {
      {R"({"type": "phong", "diffuse": 0.2, "specular": 0.3, "exponent": 3e9})",
       R"({"type": "quad", "corner": [-0.5, 1, -0.5], "edge_u": [0, 0, 1], "edge_v": [1, 0, 0], "radiance": 1})"},
      {R"({"type": "blinn_phong", "diffuse": 0.2, "specular": 0.3, "exponent": 10})",
       R"({"type": "quad", "corner": [-0.5, 1, -0.5], "edge_u": [0, 0, 1], "edge_v": [1, 0, 0], "radiance": 1})"},
      {R"({"type": "phong", "diffuse": 0.2, "specular": 0.3, "exponent": 10})",
       R"({"type": "sphere", "center": [0, 1, 0], "radius": 0.2, "radiance": 1})"},
  };
  int ran = 0;
  for (const auto& [material, light] : cases) {
    std::optional<Scene> scene;
    try {
      scene.emplace(test::scene_from_json(receiver_scene(material, light)));
    } catch (const InputError&) {
      continue;  // that light or material type is not in this build yet
    }
    ++ran;
    RenderOptions o;
    o.estimator = Estimator::Analytic;
    try {
      make_integrator(*scene, o);
      ADD_FAILURE() << "no error for " << material << " under " << light;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("material \"m\""), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("lights[0]"), std::string::npos) << e.what();
    }
  }
  if (ran == 0) GTEST_SKIP() << "no extended light types in this build yet";
}

}  // namespace
}  // namespace radiant
