// The classic modes' stand-ins for extended lights (docs/shading_modes.md,
// src/lights/stand_in.h) against closed forms: a quad or mesh light's point
// stand-in of intensity L A cos(theta) gives a Lambert receiver far from the
// light its exact irradiance (Lambert's polygon formula) to O((size/d)^2); a
// sphere light's isotropic stand-in L pi r^2 is exact wherever the sphere is
// above the horizon; an environment becomes its mean radiance in the
// ambient term.
#include "integrators/classic.h"

#include "bsdfs/lambert.h"
#include "lights/environment.h"
#include "lights/mesh.h"
#include "lights/stand_in.h"
#include "support/closed_forms.h"
#include "support/scene_support.h"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

namespace radiant {
namespace {

constexpr double kPiD = 3.14159265358979323846;
constexpr float kRho = 0.8f;

RenderOptions phong_options() {
  RenderOptions o;
  o.shading = ShadingMode::Phong;
  o.shadows = true;  // the light's own surface must not shadow its stand-in
  return o;
}

std::string scene_with_light(const std::string& light) {
  return R"({"camera": {"resolution": [1, 1]}, "lights": [)" + light + "]}";
}

// The radiance the classic model reflects at x (normal n, viewed along n)
// from a Lambert surface of albedo kRho.
double classic_radiance(const Scene& scene, test::DVec3 x, test::DVec3 n) {
  const ClassicIntegrator classic(scene, phong_options());
  const Lambert lambert{Rgb(kRho)};
  const Vec3 nf(n);
  return classic.local_model(Vec3(x), nf, nf, Frame::from_normal(nf).s, nf, lambert).x;
}

// Rotation of v about the unit axis a by angle t (Rodrigues).
test::DVec3 rotate(test::DVec3 v, test::DVec3 a, double t) {
  return v * std::cos(t) + glm::cross(a, v) * std::sin(t) + a * glm::dot(a, v) * (1.0 - std::cos(t));
}

// Receivers at distance d from the origin along u, their normals turned 35
// degrees away from the direction back to the origin.
struct Receiver {
  test::DVec3 x, n;
};
Receiver receiver_at(test::DVec3 u, double d) {
  const test::DVec3 axis = glm::normalize(glm::cross(u, test::DVec3(0, 1, 0)));
  return {d * u, rotate(-u, axis, 35.0 * kPiD / 180.0)};
}

TEST(ClassicStandIn, QuadPointLightApproachesExactIrradianceFarAway) {
  // A 0.5 x 0.3 quad (A 0.15) centred at the origin facing +z, seen from 50
  // degrees off its normal: the cosine and the area both matter.
  const double L = 3.0;
  const Scene scene = test::scene_from_json(scene_with_light(
      R"({"type": "quad", "corner": [-0.25, -0.15, 0], "edge_u": [0.5, 0, 0], "edge_v": [0, 0.3, 0], "radiance": 3})"));
  const std::vector<test::DVec3> quad = {{-0.25, -0.15, 0}, {0.25, -0.15, 0}, {0.25, 0.15, 0}, {-0.25, 0.15, 0}};
  const double t = 50.0 * kPiD / 180.0;
  const test::DVec3 u(std::sin(t), 0.0, std::cos(t));
  double previous = 1e30;
  for (const double d : {1.0, 2.0, 4.0, 8.0, 16.0, 32.0}) {
    const Receiver r = receiver_at(u, d);
    const double exact = kRho / kPiD * test::polygon_irradiance(L, quad, r.x, r.n);
    const double got = classic_radiance(scene, r.x, r.n);
    const double err = std::abs(got - exact) / exact;
    // Quadratic in size / distance: about 4x smaller per doubling.
    EXPECT_LT(err, previous / 3.0) << "d " << d << " got " << got << " exact " << exact;
    previous = err;
  }
  EXPECT_LT(previous, 1e-3);
}

TEST(ClassicStandIn, SphereLightMatchesClosedFormExactlyAboveTheHorizon) {
  // A uniform sphere has intensity L pi r^2 in every direction, so the
  // stand-in is exact (not only far away) while the sphere is above the
  // horizon; its shadow ray stops at the sphere's surface.
  const Scene scene = test::scene_from_json(
      scene_with_light(R"({"type": "sphere", "center": [0, 0, 0], "radius": 0.5, "radiance": 2})"));
  for (const double theta_deg : {0.0, 30.0, 55.0}) {
    const double theta = theta_deg * kPiD / 180.0;
    const test::DVec3 x(0, 0, 2), n = rotate(test::DVec3(0, 0, -1), test::DVec3(0, 1, 0), theta);
    const double exact = kRho / kPiD * test::sphere_irradiance(2.0, 0.5, 2.0, theta);
    EXPECT_NEAR(classic_radiance(scene, x, n), exact, 2e-6 * exact) << theta_deg;
  }
}

TEST(ClassicStandIn, MeshLightFarFieldAndPowerMatchTheMesh) {
  // A zigzag strip of 40 triangles (normals alternating 45 degrees either
  // side of +z): more triangles than stand-ins, so they are grouped.
  TriangleMesh mesh;
  for (int i = 0; i <= 20; ++i) {
    const float x = 0.05f * float(i), z = (i % 2) * 0.05f;
    mesh.positions.push_back(Vec3(x - 0.5f, -0.25f, z));
    mesh.positions.push_back(Vec3(x - 0.5f, 0.25f, z));
  }
  for (uint32_t i = 0; i < 20; ++i) {
    const uint32_t a = 2 * i, b = 2 * i + 1, c = 2 * i + 2, d = 2 * i + 3;
    mesh.indices.insert(mesh.indices.end(), {a, c, b, b, c, d});
  }
  mesh.finish();
  const Rgb L(2.0f, 1.0f, 0.5f);
  const MeshLight light(&mesh, {L});
  const StandIn s = light.stand_in();
  ASSERT_EQ(s.lights.size(), size_t(MeshLight::kMaxStandIns));
  double power = 0.0;
  for (const auto& l : s.lights) power += l->power();
  EXPECT_NEAR(power, light.power(), 1e-5 * light.power());

  // Far field: the stand-ins' irradiance against Lambert's formula summed
  // over the triangles whose emitting side faces the receiver.
  const test::DVec3 u = glm::normalize(test::DVec3(0.4, 0.3, 1.0));
  for (const double d : {8.0, 64.0}) {
    const Receiver r = receiver_at(u, d);
    double exact = 0.0;
    for (size_t t = 0; t < mesh.triangle_count(); ++t) {
      const test::DVec3 a(mesh.vertex(t, 0)), b(mesh.vertex(t, 1)), c(mesh.vertex(t, 2));
      if (glm::dot(glm::cross(b - a, c - a), r.x - a) <= 0.0) continue;
      exact += test::polygon_irradiance(L.x, {a, b, c}, r.x, r.n);
    }
    double got = 0.0;
    const ShadingPoint sp{Vec3(r.x), Vec3(r.n), Vec3(r.n)};
    for (const auto& l : s.lights) {
      const auto ls = l->sample_li(sp, Vec2(0.5f), LightStrategy::Best);
      if (ls) got += ls->li.x * std::max(0.0, glm::dot(test::DVec3(ls->wi), r.n));
    }
    EXPECT_NEAR(got, exact, (d < 10.0 ? 2e-2 : 5e-4) * exact) << "d " << d;
  }
}

TEST(ClassicStandIn, CurvedMeshLightCostsBoundedTermsAndKeepsItsPower) {
  // A dome of 64 x 32 quads (4096 triangles, as many normals): each
  // stand-in gathers its run's normals into at most 96 bins.
  TriangleMesh mesh;
  const int n_phi = 64, n_theta = 32;
  for (int i = 0; i <= n_theta; ++i)
    for (int j = 0; j <= n_phi; ++j) {
      const float theta = 0.5f * kPi * float(i) / n_theta, phi = 2.0f * kPi * float(j) / n_phi;
      mesh.positions.push_back(Vec3(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)));
    }
  const auto at = [&](int i, int j) { return uint32_t(i * (n_phi + 1) + j); };
  for (int i = 0; i < n_theta; ++i)
    for (int j = 0; j < n_phi; ++j)
      mesh.indices.insert(mesh.indices.end(),
                          {at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j), at(i + 1, j + 1), at(i, j + 1)});
  mesh.finish();
  const MeshLight light(&mesh, {Rgb(1.5f)});
  const StandIn s = light.stand_in();
  ASSERT_EQ(s.lights.size(), size_t(MeshLight::kMaxStandIns));
  double power = 0.0;
  for (const auto& l : s.lights) {
    power += l->power();
    EXPECT_LE(dynamic_cast<const StandInPointLight&>(*l).face_count(), 96u);
  }
  EXPECT_NEAR(power, light.power(), 1e-4 * light.power());
}

TEST(ClassicStandIn, EnvironmentBecomesItsMeanRadianceInTheAmbientTerm) {
  const Scene scene = test::scene_from_json(R"({"camera": {"resolution": [1, 1]}, "ambient": 0.1,
      "lights": [{"type": "environment", "radiance": [0.2, 0.4, 0.6]}]})");
  const ClassicIntegrator classic(scene, phong_options());
  EXPECT_EQ(classic.ambient(), Rgb(0.1f) + Rgb(0.2f, 0.4f, 0.6f));
  EXPECT_TRUE(classic.lights().empty());
}

TEST(ClassicStandIn, EnvironmentSunBecomesADirectionalLightWithItsExactIrradiance) {
  // A 64 x 32 map: grey 0.1 everywhere but a 2 x 2 "sun" of radiance
  // (500, 400, 300) at texels x 40..41, y 9..10.
  const int w = 64, h = 32;
  std::vector<Rgb> texels(size_t(w) * h, Rgb(0.1f));
  for (int y = 9; y <= 10; ++y)
    for (int x = 40; x <= 41; ++x) texels[size_t(y) * w + x] = Rgb(500.0f, 400.0f, 300.0f);
  const EnvironmentLight env(w, h, texels);
  const StandIn s = env.stand_in();
  ASSERT_EQ(s.lights.size(), 1u);

  // The ambient term: the mean radiance of the other texels over the sphere.
  double rest = 0.0;
  for (int y = 0; y < h; ++y) {
    const double omega = 2.0 * kPiD * (std::cos(kPiD * y / h) - std::cos(kPiD * (y + 1) / h)) / w;
    for (int x = 0; x < w; ++x)
      if (!(y >= 9 && y <= 10 && x >= 40 && x <= 41)) rest += 0.1 * omega;
  }
  EXPECT_NEAR(s.ambient.x, rest / (4.0 * kPiD), 1e-6);

  // The irradiance of the sun on receivers that see it whole, against a
  // midpoint quadrature of L max(0, n.w) over its texels (dw = 2 pi^2
  // sin(theta) du dv), per channel.
  const test::DVec3 centre(EnvironmentLight::uv_to_direction(Vec2(41.0f / w, 10.0f / h)));
  const test::DVec3 axis = glm::normalize(glm::cross(centre, test::DVec3(0, 1, 0)));
  for (const double tilt : {0.0, 40.0, 70.0}) {
    const test::DVec3 n = rotate(centre, axis, tilt * kPiD / 180.0);
    constexpr int kSub = 64;
    double exact = 0.0;
    for (int y = 9 * kSub; y < 11 * kSub; ++y)
      for (int x = 40 * kSub; x < 42 * kSub; ++x) {
        const Vec2 uv((x + 0.5f) / float(w * kSub), (y + 0.5f) / float(h * kSub));
        const test::DVec3 d(EnvironmentLight::uv_to_direction(uv));
        const double dw = 2.0 * kPiD * kPiD * std::sin(kPiD * uv.y) / (double(w) * kSub * h * kSub);
        exact += std::max(0.0, glm::dot(n, d)) * dw;
      }
    const ShadingPoint sp{Vec3(0.0f), Vec3(n), Vec3(n)};
    const auto ls = s.lights[0]->sample_li(sp, Vec2(0.5f), LightStrategy::Best);
    ASSERT_TRUE(ls);
    const double cos_i = glm::dot(test::DVec3(ls->wi), n);
    for (int c = 0; c < 3; ++c) {
      const double L = c == 0 ? 500.0 : c == 1 ? 400.0 : 300.0;
      EXPECT_NEAR(ls->li[c] * cos_i, L * exact, 2e-4 * L * exact) << "tilt " << tilt << " channel " << c;
    }
  }

  // A map without bright texels keeps its whole mean in the ambient term.
  const EnvironmentLight dim(w, h, std::vector<Rgb>(size_t(w) * h, Rgb(0.3f)));
  EXPECT_TRUE(dim.stand_in().lights.empty());
  EXPECT_EQ(dim.stand_in().ambient, dim.mean_radiance());
}

TEST(ClassicStandIn, AutoAmbientReflectsTheStandIns) {
  // A floor under a quad light only: the delta lights alone give no ambient
  // term; the classic modes' "auto" reflects the stand-in's light.
  const Scene scene = test::scene_from_json(R"({"camera": {"resolution": [1, 1]}, "ambient": "auto",
      "materials": {"m": {"type": "lambert", "albedo": 0.5}},
      "shapes": [{"type": "quad", "corner": [-1, 0, -1], "edge_u": [0, 0, 2], "edge_v": [2, 0, 0], "material": "m"}],
      "lights": [{"type": "quad", "corner": [-0.1, 1, -0.1], "edge_u": [0.2, 0, 0], "edge_v": [0, 0, 0.2],
                  "radiance": 10}]})");
  const ClassicIntegrator classic(scene, phong_options());
  EXPECT_EQ(auto_ambient(scene), Rgb(0.0f));
  EXPECT_GT(classic.ambient().x, 0.0f);
  EXPECT_EQ(classic.ambient(), auto_ambient(scene, classic.lights()));
}

TEST(ClassicStandIn, SummaryNamesEveryStandIn) {
  const Scene scene = test::scene_from_json(R"({"camera": {"resolution": [1, 1]}, "lights": [
      {"type": "quad", "corner": [0, 1, 0], "edge_u": [1, 0, 0], "edge_v": [0, 0, 1], "radiance": 1},
      {"type": "quad", "corner": [0, 2, 0], "edge_u": [1, 0, 0], "edge_v": [0, 0, 1], "radiance": 1},
      {"type": "point", "position": [0, 1, 0], "intensity": 1},
      {"type": "sphere", "center": [0, 3, 0], "radius": 0.1, "radiance": 1}]})");
  EXPECT_EQ(stand_in_summary(scene),
            "2 x quad -> point light at its centre, intensity L A cos(theta); "
            "sphere -> isotropic point light at its centre, intensity L pi r^2");
  EXPECT_EQ(ClassicIntegrator(scene, phong_options()).lights().size(), 4u);
}

}  // namespace
}  // namespace radiant
