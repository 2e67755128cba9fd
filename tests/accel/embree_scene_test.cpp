// Every Embree interface (single rays, 8- and 16-wide packets, streams)
// returns the same hits and the same occlusion as single rays, and the ray
// counters count what a render traces.
#include <radiant/hash.h>
#include <radiant/render.h>
#include <radiant/sampling.h>

#include <gtest/gtest.h>

#include "support/scene_support.h"

namespace radiant {
namespace {

Scene traced_scene() {
  return test::scene_from_json(R"({
    "camera": {"position": [0, 1.5, 3], "look_at": [0, 0.3, 0], "fov_y": 50, "resolution": [37, 29]},
    "materials": {"m": {"type": "lambert", "albedo": 0.5}},
    "shapes": [
      {"type": "quad", "corner": [-2, 0, -2], "edge_u": [0, 0, 4], "edge_v": [4, 0, 0], "material": "m"},
      {"type": "sphere", "center": [0.3, 0.4, 0], "radius": 0.4, "material": "m"},
      {"type": "sphere", "center": [-0.6, 0.35, 0.2], "radius": 0.3, "tessellation": [9, 14], "material": "m"}
    ],
    "lights": [{"type": "quad", "corner": [-0.5, 1.6, -0.5], "edge_u": [1, 0, 0], "edge_v": [0, 0, 1], "radiance": 5}]
  })");
}

// Camera rays of the whole image plus random rays from random points, with
// a mix of finite and infinite tfar and both masks: an odd count, so the last
// packet is partly empty.
std::vector<Ray> ray_mix(const Scene& scene) {
  std::vector<Ray> rays;
  for (int y = 0; y < scene.camera.height(); ++y)
    for (int x = 0; x < scene.camera.width(); ++x) rays.push_back(scene.camera.generate_ray(Vec2(x + 0.5f, y + 0.5f)));
  for (uint32_t i = 0; i < 1001; ++i) {
    const uint64_t h = hash_values(i, 77u);
    Ray r;
    r.o = Vec3(bits_to_unit_float(uint32_t(h)) * 2 - 1, bits_to_unit_float(uint32_t(h >> 32)) * 1.5f, 0.9f);
    r.d = square_to_uniform_sphere(Vec2(bits_to_unit_float(uint32_t(h >> 8)), bits_to_unit_float(uint32_t(h >> 40))));
    r.tfar = (i % 3 == 0) ? kInfinity : 0.3f + float(i % 7);
    r.mask = (i % 5 == 0) ? kMaskEmitter : ~0u;
    rays.push_back(r);
  }
  return rays;
}

class TraceModes : public ::testing::TestWithParam<TraceMode> {};

TEST_P(TraceModes, MatchSingleRays) {
  const Scene scene = traced_scene();
  const std::vector<Ray> rays = ray_mix(scene);
  std::vector<RayHit> single(rays.size()), batched(rays.size());
  std::vector<uint8_t> blocked_single(rays.size()), blocked_batched(rays.size());
  scene.accel().intersect(rays, single, TraceMode::Single);
  scene.accel().intersect(rays, batched, GetParam(), true);
  scene.accel().occluded(rays, blocked_single, TraceMode::Single);
  scene.accel().occluded(rays, blocked_batched, GetParam());
  size_t hits = 0, blocked = 0;
  for (size_t i = 0; i < rays.size(); ++i) {
    ASSERT_EQ(single[i].geom_id, batched[i].geom_id) << "ray " << i;
    ASSERT_EQ(single[i].prim_id, batched[i].prim_id) << "ray " << i;
    if (single[i].hit()) {
      ++hits;
      EXPECT_NEAR(single[i].t, batched[i].t, 1e-5f * single[i].t) << "ray " << i;
      EXPECT_NEAR(single[i].uv.x, batched[i].uv.x, 1e-4f);
      EXPECT_NEAR(glm::length(single[i].ng - batched[i].ng), 0.0f, 1e-4f * glm::length(single[i].ng));
    }
    ASSERT_EQ(blocked_single[i], blocked_batched[i]) << "ray " << i;
    blocked += blocked_single[i];
    // Occlusion agrees with the closest hit.
    EXPECT_EQ(bool(blocked_single[i]), single[i].hit()) << "ray " << i;
  }
  // The mix has both outcomes in quantity.
  EXPECT_GT(hits, rays.size() / 4);
  EXPECT_LT(hits, rays.size() * 9 / 10);
  EXPECT_GT(blocked, rays.size() / 4);
}

INSTANTIATE_TEST_SUITE_P(EmbreeScene, TraceModes,
                         ::testing::Values(TraceMode::Single, TraceMode::Packet8, TraceMode::Packet16,
                                           TraceMode::Stream),
                         [](const auto& info) { return std::string(to_string(info.param)); });

// Rays written into packets (RayLanes16) trace as the same rays through
// occluded(rays): an odd count, so the last packet is partly empty; its
// unused lanes report nothing, and the rays are counted once.
TEST(EmbreeScene, OccludedPacketsMatchRays) {
  const Scene scene = traced_scene();
  const std::vector<Ray> rays = ray_mix(scene);
  ASSERT_NE(rays.size() % RayLanes16::kWidth, 0u);
  std::vector<RayLanes16> packets((rays.size() + RayLanes16::kWidth - 1) / RayLanes16::kWidth);
  for (size_t i = 0; i < rays.size(); ++i) packets[i / 16].set(i % 16, rays[i]);
  std::vector<uint8_t> expected(rays.size()), blocked(rays.size() + 20, 7);
  scene.accel().occluded(rays, expected, TraceMode::Single);
  const RayCounts before = scene.accel().ray_counts();
  scene.accel().occluded(packets, rays.size(), blocked);
  EXPECT_EQ(scene.accel().ray_counts().occluded - before.occluded, rays.size());
  size_t n = 0;
  for (size_t i = 0; i < rays.size(); ++i) {
    ASSERT_EQ(blocked[i], expected[i]) << "ray " << i;
    n += expected[i];
  }
  for (size_t i = rays.size(); i < blocked.size(); ++i) EXPECT_EQ(blocked[i], 7) << i;
  // Every lane of a packet carries blocked rays and clear ones.
  for (size_t lane = 0; lane < RayLanes16::kWidth; ++lane) {
    size_t in_lane = 0, lane_blocked = 0;
    for (size_t i = lane; i < rays.size(); i += RayLanes16::kWidth, ++in_lane) lane_blocked += expected[i];
    EXPECT_GT(lane_blocked, 0u) << lane;
    EXPECT_LT(lane_blocked, in_lane) << lane;
  }
  EXPECT_GT(n, rays.size() / 4);
  EXPECT_LT(n, rays.size() * 9 / 10);
  // What a ray reads back is what was written, and the constant fields.
  const Ray r = packets[2].ray(5);
  EXPECT_EQ(r.o, rays[37].o);
  EXPECT_EQ(r.d, rays[37].d);
  EXPECT_EQ(r.mask, rays[37].mask);
  EXPECT_EQ(packets[2].id[5], 5u);
  EXPECT_EQ(packets[2].time[5], 0.0f);
  EXPECT_EQ(packets[2].flags[5], 0u);
}

TEST(EmbreeSceneCounts, CountQueriesPerKind) {
  const Scene scene = traced_scene();
  const std::vector<Ray> rays = ray_mix(scene);
  std::vector<RayHit> hits(rays.size());
  std::vector<uint8_t> blocked(rays.size());
  const RayCounts before = scene.accel().ray_counts();
  scene.accel().intersect(rays, hits, TraceMode::Packet16);
  scene.accel().occluded(rays, blocked, TraceMode::Stream);
  scene.accel().occluded(rays[0]);
  const RayCounts after = scene.accel().ray_counts();
  EXPECT_EQ(after.closest - before.closest, rays.size());
  EXPECT_EQ(after.occluded - before.occluded, rays.size() + 1);
}

// A light-only render of a floor fully lit by one quad light: every camera
// ray hits the floor and every sample casts exactly one shadow ray and no
// other ray.
TEST(EmbreeSceneCounts, RenderCountsEveryRay) {
  const Scene scene = test::scene_from_json(R"({
    "camera": {"position": [0, 3, 0.01], "look_at": [0, 0, 0], "fov_y": 30, "resolution": [12, 10]},
    "materials": {"m": {"type": "lambert", "albedo": 0.5}},
    "shapes": [{"type": "quad", "corner": [-5, 0, -5], "edge_u": [0, 0, 10], "edge_v": [10, 0, 0], "material": "m"}],
    "lights": [{"type": "quad", "corner": [-0.5, 4, -0.5], "edge_u": [1, 0, 0], "edge_v": [0, 0, 1], "radiance": 5}]
  })");
  RenderOptions o;
  o.spp = 7;
  o.estimator = Estimator::Light;
  o.quiet = true;
  RenderStats stats;
  render(scene, o, {}, &stats);
  EXPECT_EQ(stats.camera_rays, 12u * 10u * 7u);
  EXPECT_EQ(stats.shadow_rays, 12u * 10u * 7u);
  EXPECT_EQ(stats.bsdf_rays, 0u);
  // mis adds one BSDF ray per sample.
  o.estimator = Estimator::Mis;
  render(scene, o, {}, &stats);
  EXPECT_EQ(stats.shadow_rays, 12u * 10u * 7u);
  EXPECT_EQ(stats.bsdf_rays, 12u * 10u * 7u);
}

}  // namespace
}  // namespace radiant
