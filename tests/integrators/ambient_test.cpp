// The ambient term of the classic modes (src/integrators/ambient.cpp,
// classic.h): a constant c_a adds albedo * c_a; "auto" derives c_a from the
// directly lit surfaces, checked against closed forms; the reference ignores
// it. Also the toon mode's few distinct levels.
#include "integrators/classic.h"

#include <radiant/render.h>
#include <radiant/sampler.h>

#include "support/scene_support.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

namespace radiant {
namespace {

constexpr double kPiD = 3.14159265358979323846;

RenderOptions options_for(ShadingMode mode, int spp = 1) {
  RenderOptions o;
  o.shading = mode;
  o.spp = spp;
  o.sampler = SamplerType::Independent;
  o.seed = 5;
  o.quiet = true;
  return o;
}

double rel(double a, double b) { return std::abs(a - b) / std::abs(b); }

// A 1 m square Lambert floor (albedo 0.7 / 0.5 / 0.3) seen from above, an
// "ambient" field and the given lights.
std::string floor_scene(const std::string& ambient, const std::string& lights) {
  return R"({
    "camera": {"type": "orthographic", "position": [0, 2, 0], "look_at": [0, 0, 0], "up": [0, 0, -1],
               "height": 0.5, "resolution": [2, 2]},
    "materials": {"floor": {"type": "lambert", "albedo": [0.7, 0.5, 0.3]}},
    "shapes": [{"type": "quad", "corner": [-0.5, 0, -0.5], "edge_u": [0, 0, 1], "edge_v": [1, 0, 0],
                "material": "floor"}],
    "ambient": )" + ambient + R"(,
    "lights": [)" + lights + R"(]
  })";
}

TEST(AmbientTerm, ConstantAddsAlbedoTimesValueInEveryClassicModeAndNotInTheReference) {
  const Scene scene = test::scene_from_json(floor_scene("[0.1, 0.2, 0.4]", ""));
  const Rgb expected = Rgb(0.7f, 0.5f, 0.3f) * Rgb(0.1f, 0.2f, 0.4f);
  for (const ShadingMode mode : {ShadingMode::Flat, ShadingMode::Gouraud, ShadingMode::Phong, ShadingMode::Toon}) {
    const Image image = render(scene, options_for(mode), {});
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(image.at(c, 1, 1), expected[c], 1e-7f) << to_string(mode) << c;
  }
  const Image reference = render(scene, options_for(ShadingMode::Reference, 4), {});
  for (int c = 0; c < 3; ++c) EXPECT_EQ(reference.at(c, 1, 1), 0.0f);
}

TEST(AmbientTerm, ConstantAddsToTheDirectTerm) {
  // Directional light at 35 degrees: (rho/pi) E cos + rho c_a.
  const double theta = 35.0 * kPiD / 180.0, e = 2.0;
  const std::string light = R"({"type": "directional", "direction": [)" + std::to_string(-std::sin(theta)) +
                            ", " + std::to_string(-std::cos(theta)) + R"(, 0], "irradiance": 2})";
  const Scene scene = test::scene_from_json(floor_scene("0.25", light));
  for (const ShadingMode mode : {ShadingMode::Flat, ShadingMode::Gouraud, ShadingMode::Phong}) {
    const Image image = render(scene, options_for(mode), {});
    const double rho = 0.7;
    EXPECT_LT(rel(image.at(0, 0, 1), rho / kPiD * e * std::cos(theta) + rho * 0.25), 1e-5) << to_string(mode);
  }
}

TEST(AmbientTerm, AutoIsRhoEOverPiForALambertQuadUnderADirectionalLight) {
  // Every point reflects (rho/pi) E cos(theta); the back face nothing.
  for (const double deg : {0.0, 50.0}) {
    const double theta = deg * kPiD / 180.0;
    const std::string light = R"({"type": "directional", "direction": [0, )" + std::to_string(-std::cos(theta)) +
                              ", " + std::to_string(std::sin(theta)) + R"(], "irradiance": 3})";
    const Scene scene = test::scene_from_json(floor_scene(R"("auto")", light));
    const Rgb ca = auto_ambient(scene);
    const double cos_t = std::cos(theta);
    const double expected[3] = {0.7 * 3 * cos_t / kPiD, 0.5 * 3 * cos_t / kPiD, 0.3 * 3 * cos_t / kPiD};
    for (int c = 0; c < 3; ++c) EXPECT_LT(rel(ca[c], expected[c]), 1e-5) << deg << " " << c;
    // The integrator resolves it once and adds albedo * c_a.
    const ClassicIntegrator flat(scene, options_for(ShadingMode::Flat));
    EXPECT_EQ(flat.ambient(), ca);
    const Image image = render(scene, options_for(ShadingMode::Flat), {});
    EXPECT_LT(rel(image.at(0, 1, 0), 0.7 * 3 * cos_t / kPiD + 0.7 * ca.x), 1e-5);
  }
}

TEST(AmbientTerm, AutoWeighsSurfacesByArea) {
  // A lit 1 m^2 floor and an unlit 3 m^2 wall parallel to the light (and out
  // of its way): c_a = (1/4) rho E / pi. Unweighted, it would be 1/2.
  const Scene scene = test::scene_from_json(R"({
    "camera": {"type": "orthographic", "position": [0, 2, 0], "look_at": [0, 0, 0], "up": [0, 0, -1]},
    "materials": {"m": {"type": "lambert", "albedo": 0.6}},
    "shapes": [{"type": "quad", "corner": [-0.5, 0, -0.5], "edge_u": [0, 0, 1], "edge_v": [1, 0, 0], "material": "m"},
               {"type": "quad", "corner": [3, 0, 0], "edge_u": [0, 3, 0], "edge_v": [0, 0, 1], "material": "m"}],
    "ambient": "auto",
    "lights": [{"type": "directional", "direction": [0, -1, 0], "irradiance": 2}]
  })");
  const double expected = 0.25 * 0.6 * 2 / kPiD;
  EXPECT_LT(rel(auto_ambient(scene).x, expected), 1e-5);
  EXPECT_GT(rel(auto_ambient(scene).x, 2.0 * expected), 0.4);
}

TEST(AmbientTerm, AutoMatchesTheSolidAngleOfASquareUnderAPointLight) {
  // A point light at height h over the centre of an a x a square:
  // int I cos / r^2 dA = I Omega, Omega = 4 atan(a^2 / (2 h sqrt(4 h^2 + 2 a^2))),
  // so c_a = rho I Omega / (pi a^2).
  const double a = 1.0, h = 0.4, intensity = 2.0, rho = 0.7;
  const Scene scene = test::scene_from_json(
      floor_scene(R"("auto")", R"({"type": "point", "position": [0, 0.4, 0], "intensity": 2})"));
  const double omega = 4.0 * std::atan(a * a / (2.0 * h * std::sqrt(4.0 * h * h + 2.0 * a * a)));
  const double expected = rho * intensity * omega / (kPiD * a * a);
  const double got = auto_ambient(scene).x;
  // Stratified points: far closer than the spread of cos / r^2 over the
  // square (a factor 5 between centre and corners); even 64 points land near.
  EXPECT_LT(rel(got, expected), 1e-4) << got << " vs " << expected;
  EXPECT_LT(rel(auto_ambient(scene, 64).x, expected), 2e-2);
}

TEST(AmbientTerm, AutoOnATrueSphereIsAQuarterOfTheLitSideAndSkipsItsInside) {
  // Outside: int (rho/pi) E max(0, cos) dA = (rho/pi) E pi R^2 over 4 pi R^2;
  // the inside faces see the light only through the sphere (shadowed).
  const Scene scene = test::scene_from_json(R"({
    "camera": {"position": [0, 0, 5], "look_at": [0, 0, 0]},
    "materials": {"m": {"type": "lambert", "albedo": 0.8}},
    "shapes": [{"type": "sphere", "center": [0, 0, 0], "radius": 0.7, "material": "m"}],
    "ambient": "auto",
    "lights": [{"type": "directional", "direction": [0.3, -1, 0.2], "irradiance": 1.5}]
  })");
  const double expected = 0.8 * 1.5 / kPiD / 4.0;
  EXPECT_LT(rel(auto_ambient(scene).x, expected), 1e-4) << auto_ambient(scene).x;
}

TEST(AmbientTerm, AutoIsZeroWithoutDeltaLights) {
  const Scene scene = test::scene_from_json(floor_scene(R"("auto")", ""));
  EXPECT_EQ(auto_ambient(scene), Rgb(0.0f));
}

TEST(ToonShading, BandsAreMidpointsOfEqualIntervals) {
  EXPECT_EQ(toon_band(-0.3f, 4), 0.0f);
  EXPECT_EQ(toon_band(0.0f, 4), 0.0f);
  EXPECT_EQ(toon_band(0.1f, 4), 0.125f);
  EXPECT_EQ(toon_band(0.26f, 4), 0.375f);
  EXPECT_EQ(toon_band(0.74f, 4), 0.625f);
  EXPECT_EQ(toon_band(0.99f, 4), 0.875f);
  EXPECT_EQ(toon_band(1.0f, 4), 0.875f);
}

TEST(ToonShading, HasAFewLevelsAHighlightAndDarkEdges) {
  // A true glossy sphere, orthographic view, one directional light: the
  // picture takes the band levels (with or without the highlight) and black.
  const Scene scene = test::scene_from_json(R"({
    "camera": {"type": "orthographic", "position": [0, 0, 4], "look_at": [0, 0, 0], "height": 2.2,
               "resolution": [64, 64]},
    "materials": {"g": {"type": "phong", "diffuse": 0.5, "specular": 0.4, "exponent": 15, "variant": "normalized"}},
    "shapes": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "g"}],
    "lights": [{"type": "directional", "direction": [-0.4, -0.5, -1], "irradiance": 2}]
  })");
  const Image toon = render(scene, options_for(ShadingMode::Toon), {});
  const Image phong = render(scene, options_for(ShadingMode::Phong), {});
  std::set<float> toon_levels, phong_levels;
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) {
      toon_levels.insert(toon.at(0, x, y));
      phong_levels.insert(phong.at(0, x, y));
    }

  // Every value is 0 or d_k (+ s_m): d_k = (rho/pi) E band_k, s_m = peak E band_m.
  const double d = 0.5 / kPiD * 2.0, s = 0.4 * (15 + 2) / (2 * kPiD) * 2.0;
  std::set<double> allowed = {0.0};
  for (int k = 0; k < 4; ++k) {
    allowed.insert(d * (k + 0.5) / 4);
    for (int m = 0; m < 4; ++m) allowed.insert(d * (k + 0.5) / 4 + s * (m + 0.5) / 4);
  }
  bool highlight = false;
  for (const float v : toon_levels) {
    double nearest = kInfinity;
    for (const double a : allowed) nearest = std::min(nearest, std::abs(v - a));
    EXPECT_LT(nearest, 1e-5 * std::max(1.0, double(v))) << v;
    highlight |= v > d;
  }
  EXPECT_GE(toon_levels.size(), 4u);
  EXPECT_LE(toon_levels.size(), 10u);
  EXPECT_TRUE(highlight);
  // The same scene shaded per pixel has a continuum of values.
  EXPECT_GT(phong_levels.size(), 200u);

  // Silhouette: along the lit right rim, where |n.v| < 0.25, toon is black
  // while per-pixel shading is not.
  const ClassicIntegrator toon_mode(scene, options_for(ShadingMode::Toon));
  const ClassicIntegrator phong_mode(scene, options_for(ShadingMode::Phong));
  auto sampler = make_sampler(SamplerType::Independent, 1, 0);
  int edges = 0;
  for (float x = 32.0f; x < 64.0f; x += 0.25f) {
    const Ray ray = scene.camera.generate_ray(Vec2(x, 32.0f));
    const auto hit = scene.intersect(ray);
    if (!hit || std::abs(glm::dot(hit->ns, -ray.d)) >= 0.25f) continue;
    EXPECT_EQ(toon_mode.li(ray, hit, *sampler), Rgb(0.0f)) << x;
    if (luminance(phong_mode.li(ray, hit, *sampler)) > 0.0f) ++edges;
  }
  EXPECT_GT(edges, 0);
}

}  // namespace
}  // namespace radiant
