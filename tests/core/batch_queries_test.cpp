// The tile renderer's batch queries give what the one-at-a-time queries
// give, to the bit: Camera::generate_rays against generate_ray,
// Scene::intersect into in-place hits against the optional hits, and the
// hit records built four at a time against Scene::make_hit's.
#include <gtest/gtest.h>

#include "bsdfs/lambert.h"
#include "bsdfs/phong.h"

#include <radiant/camera.h>
#include <radiant/scene.h>
#include <radiant/scene_loader.h>

#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <vector>

namespace radiant {
namespace {

bool same_bits(Vec3 a, Vec3 b) { return std::memcmp(&a, &b, sizeof(Vec3)) == 0; }

TEST(BatchQueries, GenerateRaysMatchesGenerateRay) {
  for (Projection projection : {Projection::Perspective, Projection::Orthographic}) {
    CameraDesc desc;
    desc.projection = projection;
    desc.position = {0.3f, -1.2f, 4.1f};
    desc.look_at = {-0.2f, 0.4f, 0.0f};
    desc.width_px = 37;
    desc.height_px = 23;
    const Camera camera(desc);
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    // Not a multiple of four: the tail goes one ray at a time.
    std::vector<Vec2> film(4 * 250 + 3);
    for (Vec2& f : film) f = Vec2(u(rng) * float(desc.width_px), u(rng) * float(desc.height_px));
    std::vector<Ray> rays(film.size());
    camera.generate_rays(film, rays);
    for (size_t i = 0; i < film.size(); ++i) {
      const Ray one = camera.generate_ray(film[i]);
      ASSERT_TRUE(same_bits(rays[i].o, one.o) && same_bits(rays[i].d, one.d)) << "ray " << i;
      ASSERT_EQ(rays[i].tnear, one.tnear);
      ASSERT_EQ(rays[i].tfar, one.tfar);
      ASSERT_EQ(rays[i].mask, one.mask);
    }
  }
}

// Every pixel centre of the scene's camera, plus rays that escape.
void expect_same_hits(const std::string& name) {
  SCOPED_TRACE(name);
  const Scene scene = load_scene(std::string(RADIANT_SOURCE_DIR) + "/scenes/" + name);
  std::vector<Ray> rays;
  for (int y = 0; y < scene.camera.height(); y += 4)
    for (int x = 0; x < scene.camera.width(); x += 4) rays.push_back(scene.camera.generate_ray(Vec2(x + 0.5f, y + 0.5f)));
  Ray away;
  away.o = Vec3(1e4f);
  away.d = Vec3(0.0f, 1.0f, 0.0f);
  rays.push_back(away);
  std::vector<std::optional<SurfaceHit>> full(rays.size());
  scene.intersect(rays, full);
  for (bool all_tangents : {false, true}) {
    std::vector<SurfaceHit> hits(rays.size());
    std::vector<uint8_t> found(rays.size(), 7);
    scene.intersect(rays, hits, found, all_tangents);
    size_t framed = 0, found_count = 0;
    for (size_t i = 0; i < rays.size(); ++i) {
      ASSERT_EQ(found[i], full[i].has_value() ? 1 : 0) << "ray " << i;
      if (!found[i]) continue;
      ++found_count;
      const SurfaceHit &a = hits[i], &b = *full[i];
      ASSERT_TRUE(same_bits(a.p, b.p) && same_bits(a.ng, b.ng) && same_bits(a.ns, b.ns) &&
                  same_bits(a.ng_light, b.ng_light))
          << "ray " << i;
      ASSERT_TRUE(a.t == b.t && a.surface == b.surface && a.prim == b.prim && a.bary == b.bary &&
                  a.bsdf == b.bsdf && a.light == b.light)
          << "ray " << i;
      // dpdu wherever a shading frame is built from it.
      if (all_tangents || (a.bsdf && !a.bsdf->constant_value())) {
        ++framed;
        ASSERT_TRUE(same_bits(a.dpdu, b.dpdu)) << "ray " << i;
      }
    }
    EXPECT_GT(found_count, rays.size() / 2);
    if (all_tangents) EXPECT_EQ(framed, found_count);
  }
}

TEST(BatchQueries, InPlaceHitsMatchOptionalHits) {
  expect_same_hits("default.json");
  expect_same_hits("materials/brushed_and_ggx.json");
}

// Random triangles, some degenerate (a repeated corner, three collinear
// corners, a sliver), in meshes with and without vertex normals (some of
// them zero or opposite, so that the interpolated normal can vanish), with
// uvs, with a tangent hint, beside a sphere; random (u, v) and rays from
// either side. surface_hits (four at a time where it can) against
// surface_hit (make_hit, one at a time), every field to the bit.
TEST(BatchQueries, FourWideHitsMatchMakeHit) {
  std::mt19937 rng(12);
  std::uniform_real_distribution<float> coord(-3.0f, 3.0f), unit(0.0f, 1.0f);
  const auto random_vec = [&] { return Vec3(coord(rng), coord(rng), coord(rng)); };
  Scene scene;
  scene.bsdfs.push_back(std::make_unique<Lambert>(Rgb(0.5f)));
  scene.bsdfs.push_back(std::make_unique<Phong>(Rgb(0.3f), Rgb(0.2f), 20.0f, PhongVariant::Modified));
  constexpr size_t kTriangles = 64;
  for (int kind = 0; kind < 4; ++kind) {
    auto mesh = std::make_unique<TriangleMesh>();
    for (size_t t = 0; t < kTriangles; ++t) {
      Vec3 a = random_vec(), b = random_vec(), c = random_vec();
      if (t % 8 == 1) c = a;                           // repeated corner
      if (t % 8 == 2) c = a + 2.0f * (b - a);          // collinear
      if (t % 8 == 3) c = a + 1e-20f * (b - a);        // sliver: its cross product underflows
      for (const Vec3& p : {a, b, c}) {
        mesh->indices.push_back(uint32_t(mesh->positions.size()));
        mesh->positions.push_back(p);
      }
    }
    if (kind == 1 || kind == 3) {
      for (size_t i = 0; i < mesh->positions.size(); ++i) {
        Vec3 n = glm::normalize(random_vec());
        if (i % 7 == 0) n = Vec3(0.0f);
        mesh->normals.push_back(n);
      }
      // A triangle whose normals cancel at its centre.
      mesh->normals[3] = -mesh->normals[4];
      mesh->normals[5] = Vec3(0.0f);
    }
    if (kind >= 2)
      for (size_t i = 0; i < mesh->positions.size(); ++i) mesh->uvs.push_back(Vec2(unit(rng), unit(rng)));
    mesh->finish();
    Surface s;
    s.mesh = mesh.get();
    for (size_t t = 0; t < kTriangles; ++t) s.face_bsdf.push_back(int(t % 3) - 1);  // none, Lambert, Phong
    scene.meshes.push_back(std::move(mesh));
    scene.surfaces.push_back(s);
  }
  Surface hinted = scene.surfaces[2];  // uvs and a tangent hint
  hinted.tangent = Vec3(1.0f, 0.0f, 0.0f);
  hinted.light = 0;
  scene.surfaces.push_back(hinted);
  Surface sphere;
  sphere.kind = Surface::Kind::Sphere;
  sphere.center = Vec3(0.5f, 0.0f, -1.0f);
  sphere.radius = 2.0f;
  sphere.face_bsdf = {1};
  scene.surfaces.push_back(sphere);
  scene.commit();

  // Hits at random points, and misses.
  constexpr size_t kHits = 4000;
  std::vector<Ray> rays(kHits);
  std::vector<RayHit> raw(kHits);
  for (size_t i = 0; i < kHits; ++i) {
    RayHit& h = raw[i];
    if (i % 11 == 5) continue;
    h.geom_id = unsigned(rng() % scene.surfaces.size());
    h.prim_id = unsigned(rng() % kTriangles);
    const float u = unit(rng), v = unit(rng);
    h.uv = i % 13 == 0 ? Vec2(u, 1.0f - u) : (u + v > 1.0f ? Vec2(1.0f - u, 1.0f - v) : Vec2(u, v));
    h.t = 1.0f + unit(rng);
    rays[i].o = random_vec();
    rays[i].d = glm::normalize(random_vec());
  }
  for (bool all_tangents : {false, true}) {
    std::vector<SurfaceHit> hits(kHits);
    std::vector<uint8_t> found(kHits, 7);
    scene.surface_hits(rays, raw, hits, found, all_tangents);
    size_t flipped = 0, degenerate = 0, smooth = 0;
    for (size_t i = 0; i < kHits; ++i) {
      ASSERT_EQ(found[i], raw[i].hit() ? 1 : 0) << "hit " << i;
      if (!found[i]) continue;
      const SurfaceHit &a = hits[i], b = scene.surface_hit(rays[i], raw[i]);
      ASSERT_TRUE(same_bits(a.p, b.p) && same_bits(a.ng, b.ng) && same_bits(a.ns, b.ns) &&
                  same_bits(a.ng_light, b.ng_light))
          << "hit " << i << " on surface " << raw[i].geom_id;
      ASSERT_TRUE(a.t == b.t && a.surface == b.surface && a.prim == b.prim && a.bary == b.bary &&
                  a.bsdf == b.bsdf && a.light == b.light)
          << "hit " << i;
      if (all_tangents || (a.bsdf && !a.bsdf->constant_value())) ASSERT_TRUE(same_bits(a.dpdu, b.dpdu)) << "hit " << i;
      flipped += !same_bits(a.ng, a.ng_light);
      degenerate += std::isnan(a.ng.x);
      smooth += !same_bits(a.ns, a.ng) && scene.surfaces[a.surface].kind == Surface::Kind::Triangles;
    }
    // Both sides, the degenerate triangles and interpolated normals were met.
    EXPECT_GT(flipped, kHits / 4);
    EXPECT_GT(degenerate, kHits / 40);
    EXPECT_GT(smooth, kHits / 10);
  }
}

}  // namespace
}  // namespace radiant
