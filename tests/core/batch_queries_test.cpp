// The tile renderer's batch queries give what the one-at-a-time queries
// give, to the bit: Camera::generate_rays against generate_ray, and
// Scene::intersect into in-place hits against the optional hits.
#include <gtest/gtest.h>

#include <radiant/camera.h>
#include <radiant/scene.h>
#include <radiant/scene_loader.h>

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

}  // namespace
}  // namespace radiant
