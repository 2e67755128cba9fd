// Spot light closed forms (CLOSED_FORMS.md): a Lambert receiver straight
// below the spot, with the spot's axis tilted away from it by gamma, sees
// kd / pi * I * s(gamma) / r^2, where s is 1 inside falloff_start, 0
// outside cone_angle and smoothstep(cos_outer, cos_inner, cos gamma) in
// between; the intensity that sample_li delivers, integrated over the
// sphere of directions, is 2 pi I [(1 - c_i) + (c_i - c_o) / 2], and so is
// power().
#include "lights/spot.h"

#include "support/scene_support.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace radiant {
namespace {

double deg(double a) { return a * M_PI / 180.0; }

// smoothstep(cos_outer, cos_inner, c), in double, from the cone angles.
double closed_form_falloff(double gamma_deg, double cone_deg, double start_deg) {
  const double c = std::cos(deg(gamma_deg)), co = std::cos(deg(cone_deg)), ci = std::cos(deg(start_deg));
  if (c >= ci) return 1.0;
  if (c <= co) return 0.0;
  const double t = (c - co) / (ci - co);
  return t * t * (3.0 - 2.0 * t);
}

double closed_form_power(double intensity, double cone_deg, double start_deg) {
  const double co = std::cos(deg(cone_deg)), ci = std::cos(deg(start_deg));
  return 2.0 * M_PI * intensity * ((1.0 - ci) + 0.5 * (ci - co));
}

// A tiny Lambert quad (albedo 0.5) at the origin facing +z, seen by a 1x1
// orthographic camera from +z, under a spot 2 m above it whose axis is
// tilted by gamma from -z towards +x. `cone` is the JSON of the cone keys.
Scene spot_over_receiver(double gamma_deg, const std::string& cone) {
  char buf[2048];
  std::snprintf(buf, sizeof buf, R"({
    "camera": {"type": "orthographic", "position": [0, 0, 3], "look_at": [0, 0, 0], "up": [0, 1, 0],
               "height": 1e-6, "resolution": [1, 1]},
    "materials": {"m": {"type": "lambert", "albedo": 0.5}},
    "shapes": [{"type": "quad", "corner": [-1e-6, -1e-6, 0], "edge_u": [2e-6, 0, 0], "edge_v": [0, 2e-6, 0],
                "material": "m"}],
    "lights": [{"type": "spot", "position": [0, 0, 2], "direction": [%.17g, 0, %.17g],
                "intensity": [1, 2, 3]%s}]})",
                std::sin(deg(gamma_deg)), -std::cos(deg(gamma_deg)), cone.c_str());
  return test::scene_from_json(buf);
}

void expect_receiver_matches(double gamma_deg, double cone_deg, double start_deg, const std::string& cone_json) {
  const Scene scene = spot_over_receiver(gamma_deg, cone_json);
  RenderOptions o;
  o.spp = 2;
  o.threads = 1;
  o.quiet = true;
  const double s = closed_form_falloff(gamma_deg, cone_deg, start_deg);
  for (int c : {0, 2}) {
    const double expected = 0.5 / M_PI * (c + 1.0) * s / 4.0;
    const auto e = test::render_pixel(scene, o, 0, 0, c);
    EXPECT_NEAR(e.mean, expected, 1e-5 * expected + 1e-12)
        << "gamma " << gamma_deg << " cone " << cone_deg << " start " << start_deg << " channel " << c
        << " falloff " << s;
  }
}

TEST(Spot, FullIntensityInsideTheInnerCone) {
  for (double g : {0.0, 10.0, 19.5}) expect_receiver_matches(g, 30.0, 20.0, R"(, "cone_angle": 30, "falloff_start": 20)");
}

TEST(Spot, SmoothstepBetweenTheCones) {
  // 0.96, 0.57 and 0.10 of the full intensity: a linear ramp or a
  // smoothstep in the angle instead of its cosine is off by 2 to 30%.
  for (double g : {21.0, 25.0, 28.5}) expect_receiver_matches(g, 30.0, 20.0, R"(, "cone_angle": 30, "falloff_start": 20)");
}

TEST(Spot, DarkOutsideTheOuterCone) {
  for (double g : {30.5, 60.0, 120.0, 180.0})
    expect_receiver_matches(g, 30.0, 20.0, R"(, "cone_angle": 30, "falloff_start": 20)");
}

TEST(Spot, DefaultFalloffStartIsAHardEdgeAtTheCone) {
  for (double g : {29.5, 30.5}) expect_receiver_matches(g, 30.0, 30.0, R"(, "cone_angle": 30)");
}

// The luminance of I s(w) integrated over the sphere of directions w
// leaving the spot, from what sample_li delivers at receivers 1.5 m away
// (li r^2), by the midpoint rule in the cosine to the axis (steps of 1e-4,
// so a hard edge costs at most 1e-4 relative) and the azimuth about it.
double integrated_intensity(const SpotLight& spot, Vec3 axis) {
  const Frame f = Frame::from_normal(glm::normalize(axis));
  const int n_cos = 20000, n_phi = 8;
  const double r = 1.5;
  double sum = 0.0;
  for (int i = 0; i < n_cos; ++i) {
    const double c = -1.0 + 2.0 * (i + 0.5) / n_cos, sn = std::sqrt(1.0 - c * c);
    for (int j = 0; j < n_phi; ++j) {
      const double phi = 2.0 * M_PI * (j + 0.5) / n_phi;
      const Vec3 w = f.to_world(Vec3(float(sn * std::cos(phi)), float(sn * std::sin(phi)), float(c)));
      ShadingPoint sp;
      sp.p = spot.position() + float(r) * w;
      const auto s = spot.sample_li(sp, Vec2(0.5f), LightStrategy::Best);
      if (s) sum += double(luminance(s->li)) * r * r;
    }
  }
  return sum * (2.0 / n_cos) * (2.0 * M_PI / n_phi);
}

TEST(Spot, PowerIsTheIntegralOfItsIntensity) {
  const Vec3 axis(1.0f, 2.0f, -2.0f);
  const Rgb intensity(1.0f, 2.0f, 3.0f);
  for (auto [cone, start] : {std::pair{30.0, 20.0}, {30.0, 30.0}, {90.0, 0.0}, {120.0, 60.0}, {180.0, 180.0}}) {
    const SpotLight spot(Vec3(0.5f, -1.0f, 2.0f), axis, intensity, float(cone), float(start), true);
    const double expected = closed_form_power(luminance(intensity), cone, start);
    EXPECT_NEAR(integrated_intensity(spot, axis), expected, 2e-4 * expected) << "cone " << cone << " start " << start;
    EXPECT_NEAR(spot.power(), expected, 1e-5 * expected) << "cone " << cone << " start " << start;
  }
  // A cone of 180 degrees is a point light: 4 pi I.
  EXPECT_NEAR(closed_form_power(1.0, 180.0, 180.0), 4.0 * M_PI, 1e-12);
}

}  // namespace
}  // namespace radiant
