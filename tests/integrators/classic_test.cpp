// The classic local shading models (src/integrators/classic.h): each one's
// defining property, checked against evaluations computed here
// independently, and the convergence of flat and Gouraud shading on a
// tessellated sphere towards the true sphere.
#include "integrators/classic.h"

#include <radiant/render.h>
#include <radiant/sampler.h>

#include "integrators/direct.h"
#include "support/scene_support.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>
#include <vector>

namespace radiant {
namespace {

RenderOptions classic_options(ShadingMode mode, int spp = 1) {
  RenderOptions o;
  o.shading = mode;
  o.spp = spp;
  o.sampler = SamplerType::Independent;
  o.seed = 3;
  o.quiet = true;
  return o;
}

// A tessellated (or, with tessellation "", true) glossy sphere of radius 1
// at the origin, seen from z = 4, lit by a point light off to the side.
std::string sphere_scene(const std::string& tessellation, int resolution = 64,
                         const std::string& camera_type = "perspective") {
  return R"({
    "camera": {"type": ")" + camera_type + R"(", "position": [0, 0, 4], "look_at": [0, 0, 0], )" +
         (camera_type == "perspective" ? R"("fov_y": 35)" : R"("height": 2.4)") + R"(, "resolution": [)" +
         std::to_string(resolution) + ", " +
         std::to_string(resolution) + R"(]},
    "materials": {"glossy": {"type": "phong", "diffuse": [0.6, 0.4, 0.3], "specular": 0.3,
                             "exponent": 20, "variant": "normalized"}},
    "shapes": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "glossy")" +
         (tessellation.empty() ? "" : R"(, "tessellation": )" + tessellation) + R"(}],
    "lights": [{"type": "point", "position": [2.5, 2, 3], "intensity": 12}]
  })";
}

float rel_diff(Rgb a, Rgb b) {
  const float scale = std::max(max_component(glm::abs(a)), max_component(glm::abs(b)));
  return scale > 0.0f ? max_component(glm::abs(a - b)) / scale : 0.0f;
}

// The camera ray through pixel-space point `film` and its hit.
struct Probe {
  Ray ray;
  SurfaceHit hit;
};
Probe probe_film(const Scene& scene, Vec2 film) {
  const Ray ray = scene.camera.generate_ray(film);
  const auto hit = scene.intersect(ray);
  EXPECT_TRUE(hit.has_value());
  return {ray, hit.value_or(SurfaceHit{})};
}
// The camera ray towards world point p (perspective camera).
Probe probe_point(const Scene& scene, Vec3 p) {
  Ray ray;
  ray.o = scene.camera.position();
  ray.d = glm::normalize(p - ray.o);
  const auto hit = scene.intersect(ray);
  EXPECT_TRUE(hit.has_value());
  return {ray, hit.value_or(SurfaceHit{})};
}

// Face normal, corners and centroid of the triangle under a hit.
struct Triangle {
  Vec3 v[3];
  Vec3 n[3];
  Vec3 face;
  Vec3 centroid() const { return (v[0] + v[1] + v[2]) / 3.0f; }
};
Triangle triangle_of(const Scene& scene, const SurfaceHit& hit) {
  const TriangleMesh& mesh = *scene.surfaces[hit.surface].mesh;
  Triangle t;
  for (int k = 0; k < 3; ++k) {
    t.v[k] = mesh.positions[mesh.indices[3 * hit.prim + k]];
    t.n[k] = mesh.normals[mesh.indices[3 * hit.prim + k]];
  }
  t.face = glm::normalize(glm::cross(t.v[1] - t.v[0], t.v[2] - t.v[0]));
  return t;
}

// The local model evaluated from scratch: delta lights at p with normal n,
// seen from the camera at `eye`.
Rgb evaluate(const Scene& scene, Vec3 p, Vec3 n, Vec3 tangent, Vec3 eye, const Bsdf& bsdf) {
  return delta_lights_radiance(scene, ShadingPoint{p, n, n}, Frame::from_normal_tangent(n, tangent),
                               glm::normalize(eye - p), bsdf, true);
}

TEST(ClassicShading, FlatIsConstantOverATriangleAndEqualsTheCentroidEvaluation) {
  const Scene scene = test::scene_from_json(sphere_scene("[8, 16]"));
  const ClassicIntegrator flat(scene, classic_options(ShadingMode::Flat));
  const ClassicIntegrator phong(scene, classic_options(ShadingMode::Phong));
  auto sampler = make_sampler(SamplerType::Independent, 1, 0);

  // A lit triangle to the upper right of the centre, towards the light.
  const Probe first = probe_film(scene, Vec2(40.3f, 26.7f));
  const Triangle tri = triangle_of(scene, first.hit);
  const Rgb expected = evaluate(scene, tri.centroid(), tri.face, first.hit.dpdu, scene.camera.position(),
                                *first.hit.bsdf);
  ASSERT_GT(luminance(expected), 0.05f);

  // Points all over the triangle, near its corners too.
  const Vec2 barys[] = {{1.0f / 3, 1.0f / 3}, {0.05f, 0.05f}, {0.9f, 0.05f}, {0.05f, 0.9f}, {0.45f, 0.5f}, {0.2f, 0.6f}};
  float phong_min = kInfinity, phong_max = 0.0f;
  for (const Vec2 b : barys) {
    const Vec3 p = (1.0f - b.x - b.y) * tri.v[0] + b.x * tri.v[1] + b.y * tri.v[2];
    const Probe pr = probe_point(scene, p);
    ASSERT_EQ(pr.hit.prim, first.hit.prim) << b.x << " " << b.y;
    const Rgb L = flat.li(pr.ray, pr.hit, *sampler);
    // Exactly the same colour everywhere, the centroid's.
    EXPECT_EQ(L.x, flat.li(first.ray, first.hit, *sampler).x);
    EXPECT_EQ(L.y, flat.li(first.ray, first.hit, *sampler).y);
    EXPECT_EQ(L.z, flat.li(first.ray, first.hit, *sampler).z);
    EXPECT_LT(rel_diff(L, expected), 1e-5f);
    const float lp = luminance(phong.li(pr.ray, pr.hit, *sampler));
    phong_min = std::min(phong_min, lp);
    phong_max = std::max(phong_max, lp);
  }
  // The same points under per-pixel shading vary: constancy is flat's doing.
  EXPECT_GT(phong_max - phong_min, 0.02f * phong_max);
}

TEST(ClassicShading, GouraudIsTheBarycentricBlendOfItsVertexEvaluations) {
  const Scene scene = test::scene_from_json(sphere_scene("[8, 16]"));
  const ClassicIntegrator gouraud(scene, classic_options(ShadingMode::Gouraud));
  const ClassicIntegrator phong(scene, classic_options(ShadingMode::Phong));
  auto sampler = make_sampler(SamplerType::Independent, 1, 0);

  int checked = 0;
  float largest_gap_to_phong = 0.0f;
  for (const Vec2 film : {Vec2(40.3f, 26.7f), Vec2(32.1f, 31.4f), Vec2(22.6f, 38.2f), Vec2(37.7f, 36.9f)}) {
    const Probe pr = probe_film(scene, film);
    const Triangle tri = triangle_of(scene, pr.hit);
    // Each vertex on its own: its normal, its view direction.
    Rgb c[3];
    for (int k = 0; k < 3; ++k) {
      ASSERT_GT(glm::dot(tri.n[k], glm::normalize(scene.camera.position() - tri.v[k])), 0.01f);
      c[k] = evaluate(scene, tri.v[k], tri.n[k], pr.hit.dpdu, scene.camera.position(), *pr.hit.bsdf);
    }
    const float u = pr.hit.bary.x, v = pr.hit.bary.y;
    const Rgb blend = (1.0f - u - v) * c[0] + u * c[1] + v * c[2];
    const Rgb L = gouraud.li(pr.ray, pr.hit, *sampler);
    EXPECT_LT(rel_diff(L, blend), 1e-5f) << film.x << " " << film.y;
    largest_gap_to_phong = std::max(largest_gap_to_phong, rel_diff(L, phong.li(pr.ray, pr.hit, *sampler)));
    ++checked;
  }
  EXPECT_EQ(checked, 4);
  // Gouraud is not per-pixel shading in disguise.
  EXPECT_GT(largest_gap_to_phong, 1e-2f);
}

TEST(ClassicShading, PhongIsTheEvaluationWithTheInterpolatedNormal) {
  const Scene scene = test::scene_from_json(sphere_scene("[8, 16]"));
  const ClassicIntegrator phong(scene, classic_options(ShadingMode::Phong));
  const DirectIntegrator reference(scene, classic_options(ShadingMode::Reference));
  auto sampler = make_sampler(SamplerType::Independent, 1, 0);

  float largest_gap_to_face = 0.0f;
  for (const Vec2 film : {Vec2(40.3f, 26.7f), Vec2(32.1f, 31.4f), Vec2(37.7f, 36.9f)}) {
    const Probe pr = probe_film(scene, film);
    const Triangle tri = triangle_of(scene, pr.hit);
    // The normal interpolated with Embree's barycentrics, recomputed here.
    const float u = pr.hit.bary.x, v = pr.hit.bary.y;
    const Vec3 n = glm::normalize((1.0f - u - v) * tri.n[0] + u * tri.n[1] + v * tri.n[2]);
    EXPECT_LT(glm::length(n - pr.hit.ns), 1e-5f);
    const Rgb expected = delta_lights_radiance(scene, ShadingPoint{pr.hit.p, n, pr.hit.ng},
                                               Frame::from_normal_tangent(n, pr.hit.dpdu), -pr.ray.d,
                                               *pr.hit.bsdf, true);
    const Rgb L = phong.li(pr.ray, pr.hit, *sampler);
    EXPECT_LT(rel_diff(L, expected), 1e-5f);
    // With delta lights only it is the reference's own per-pixel evaluation.
    EXPECT_LT(rel_diff(L, reference.reflected(pr.hit, -pr.ray.d, *sampler)), 1e-6f);
    // ... and not the face normal's.
    const Rgb face = delta_lights_radiance(scene, ShadingPoint{pr.hit.p, pr.hit.ng, pr.hit.ng},
                                           Frame::from_normal_tangent(pr.hit.ng, pr.hit.dpdu), -pr.ray.d,
                                           *pr.hit.bsdf, true);
    largest_gap_to_face = std::max(largest_gap_to_face, rel_diff(L, face));
  }
  EXPECT_GT(largest_gap_to_face, 1e-2f);
}

TEST(ClassicShading, TrueSphereIsShadedPerPixelInEveryClassicMode) {
  const Scene scene = test::scene_from_json(sphere_scene(""));
  auto sampler = make_sampler(SamplerType::Independent, 1, 0);
  const ClassicIntegrator phong(scene, classic_options(ShadingMode::Phong));
  for (const ShadingMode mode : {ShadingMode::Flat, ShadingMode::Gouraud}) {
    const ClassicIntegrator classic(scene, classic_options(mode));
    for (const Vec2 film : {Vec2(40.3f, 26.7f), Vec2(20.5f, 44.5f)}) {
      const Probe pr = probe_film(scene, film);
      const Rgb a = classic.li(pr.ray, pr.hit, *sampler), b = phong.li(pr.ray, pr.hit, *sampler);
      EXPECT_EQ(a.x, b.x);
      EXPECT_EQ(a.y, b.y);
      EXPECT_EQ(a.z, b.z);
    }
  }
}

TEST(ClassicShading, ExtendedLightsAreSeenAndOneSidedStandInsLightOnlyTheirFront) {
  // A quad light above a Lambert floor, emitting upwards (+y): the classic
  // modes show the light's own radiance where the camera sees it, and its
  // stand-in (intensity L A max(0, cos), classic_stand_in_test.cpp) leaves
  // the floor behind it black.
  const Scene scene = test::scene_from_json(R"({
    "camera": {"type": "orthographic", "position": [0, 3, 0], "look_at": [0, 0, 0], "up": [0, 0, -1], "height": 4,
               "resolution": [8, 8]},
    "materials": {"white": {"type": "lambert", "albedo": 0.8}},
    "shapes": [{"type": "quad", "corner": [-2, 0, -2], "edge_u": [0, 0, 4], "edge_v": [4, 0, 0],
                "material": "white"}],
    "lights": [{"type": "quad", "corner": [-0.5, 1, -0.5], "edge_u": [0, 0, 1], "edge_v": [1, 0, 0],
                "radiance": 5}]
  })");
  for (const ShadingMode mode : {ShadingMode::Flat, ShadingMode::Gouraud, ShadingMode::Phong, ShadingMode::Toon}) {
    const Image image = render(scene, classic_options(mode), {});
    EXPECT_FLOAT_EQ(image.at(0, 4, 4), 5.0f) << to_string(mode);  // the light, seen from above
    EXPECT_EQ(image.at(0, 0, 0), 0.0f) << to_string(mode);        // the floor, unlit here
  }
}

TEST(ClassicShading, FlatUnderAnOrthographicCameraViewsAlongItsAxis) {
  const Scene scene = test::scene_from_json(sphere_scene("[8, 16]", 64, "orthographic"));
  const ClassicIntegrator flat(scene, classic_options(ShadingMode::Flat));
  auto sampler = make_sampler(SamplerType::Independent, 1, 0);
  const Probe pr = probe_film(scene, Vec2(44.2f, 20.9f));
  const Triangle tri = triangle_of(scene, pr.hit);
  const Vec3 c = tri.centroid(), wo = -scene.camera.forward();
  const Rgb expected = delta_lights_radiance(scene, ShadingPoint{c, tri.face, tri.face},
                                             Frame::from_normal_tangent(tri.face, pr.hit.dpdu), wo, *pr.hit.bsdf, true);
  ASSERT_GT(luminance(expected), 0.01f);
  EXPECT_LT(rel_diff(flat.li(pr.ray, pr.hit, *sampler), expected), 1e-5f);
  // The perspective rule (towards a camera position) would differ here.
  const Rgb towards_position = evaluate(scene, c, tri.face, pr.hit.dpdu, scene.camera.position(), *pr.hit.bsdf);
  EXPECT_GT(rel_diff(towards_position, expected), 1e-3f);
}

TEST(ClassicShading, ShadowsAreTestedWhereTheModelIsEvaluated) {
  // A floor quad (triangles v0 v1 v2 and v0 v2 v3) under a point light, and a
  // small blocker whose shadow covers the first triangle's centroid only.
  const std::string scene_text = R"({
    "camera": {"type": "orthographic", "position": [0, 3, 0], "look_at": [0, 0, 0], "up": [0, 0, -1],
               "height": 2.5, "resolution": [4, 4]},
    "materials": {"m": {"type": "lambert", "albedo": 0.8}},
    "shapes": [{"type": "quad", "corner": [-1, 0, -1], "edge_u": [0, 0, 2], "edge_v": [2, 0, 0], "material": "m"},
               {"type": "quad", "corner": [-0.2166667, 1, 0.1166667], "edge_u": [0, 0, 0.1],
                "edge_v": [0.1, 0, 0], "material": "m"}],
    "lights": [{"type": "point", "position": [0, 2, 0], "intensity": 4}]
  })";
  const Scene scene = test::scene_from_json(scene_text);
  auto sampler = make_sampler(SamplerType::Independent, 1, 0);
  const auto shade_at = [&](ShadingMode mode, bool shadows, float x, float z) {
    RenderOptions o = classic_options(mode);
    o.shadows = shadows;
    const ClassicIntegrator integrator(scene, o);
    Ray ray;
    ray.o = Vec3(x, 3.0f, z);
    ray.d = Vec3(0.0f, -1.0f, 0.0f);
    const auto hit = scene.intersect(ray);
    EXPECT_TRUE(hit && hit->surface == 0 && hit->prim == 0) << x << " " << z;
    return luminance(integrator.li(ray, hit, *sampler));
  };
  const float cx = -1.0f / 3.0f, cz = 1.0f / 3.0f;  // the centroid, in the shadow
  const float px = -0.9f, pz = 0.8f;                // a lit corner of the same triangle
  EXPECT_EQ(shade_at(ShadingMode::Phong, true, cx, cz), 0.0f);
  EXPECT_GT(shade_at(ShadingMode::Phong, true, px, pz), 0.0f);
  // Flat: the centroid decides for the whole triangle.
  EXPECT_EQ(shade_at(ShadingMode::Flat, true, px, pz), 0.0f);
  EXPECT_GT(shade_at(ShadingMode::Flat, false, px, pz), 0.0f);
  // Gouraud: the three (lit) vertices decide; the shadow is missed.
  EXPECT_GT(shade_at(ShadingMode::Gouraud, true, cx, cz), 0.0f);
}

// Relative RMS difference of two renders' R channel over the whole image.
double relative_rms(const Image& a, const Image& b) {
  double se = 0.0, sum = 0.0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      const double d = double(a.at(0, x, y)) - b.at(0, x, y);
      se += d * d;
      sum += b.at(0, x, y);
    }
  const double n = double(a.width) * a.height;
  return std::sqrt(se / n) / (sum / n);
}

TEST(ClassicShading, FlatAndGouraudErrorFallsWithTessellation) {
  // Against the true sphere under the reference, with the same jittered
  // camera samples; the error includes the inscribed silhouette.
  constexpr int kResolution = 48;
  const Scene truth = test::scene_from_json(sphere_scene("", kResolution));
  const Image reference = render(truth, classic_options(ShadingMode::Reference, 2), {});
  for (const ShadingMode mode : {ShadingMode::Flat, ShadingMode::Gouraud}) {
    double previous = kInfinity, first = 0.0;
    std::string figures;
    for (const int n : {6, 12, 24, 48}) {
      const Scene tess = test::scene_from_json(
          sphere_scene("[" + std::to_string(n) + ", " + std::to_string(2 * n) + "]", kResolution));
      const double err = relative_rms(render(tess, classic_options(mode, 2), {}), reference);
      figures += " " + std::to_string(n) + ":" + std::to_string(err);
      EXPECT_LT(err, previous) << to_string(mode) << figures;
      if (n == 6) first = err;
      previous = err;
    }
    // Eight times finer cuts the error at least fivefold: it falls towards
    // zero (about as 1/n), it does not level off.
    EXPECT_LT(previous, first / 5.0) << to_string(mode) << figures;
  }
}

TEST(ClassicShading, ModesAreDeterministicAcrossThreadCounts) {
  const Scene scene = test::scene_from_json(sphere_scene("[10, 20]", 32));
  for (const ShadingMode mode : {ShadingMode::Flat, ShadingMode::Gouraud, ShadingMode::Toon}) {
    RenderOptions one = classic_options(mode, 2), many = one;
    one.threads = 1;
    many.threads = 2;
    const Image a = render(scene, one, {}), b = render(scene, many, {});
    EXPECT_EQ(a.planes[0], b.planes[0]) << to_string(mode);
  }
}

}  // namespace
}  // namespace radiant
