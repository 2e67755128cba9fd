// The delta lights' batch (integrators/delta_lights.h) against the per-hit
// path it replaces in the tile renderer: the same sums to the bit, the same
// shadow rays and contributions in each sample's order; and
// Light::sample_li_batch against sample_li for every light type.
#include <gtest/gtest.h>

#include "integrators/delta_lights.h"
#include "support/scene_support.h"

#include <radiant/integrator.h>

namespace radiant::test {
namespace {

// Three delta lights (point, spot, directional), a quad light (the default
// sample_li_batch), a constant material (Lambert) and one with a frame
// (Phong); the point light hangs inside the room, so some hits face away.
const char* kDeltaScene = R"({
    "camera": {"type": "perspective", "position": [0, 1, 3], "look_at": [0, 0.5, 0], "up": [0, 1, 0],
               "fov_y": 60, "resolution": [12, 12]},
    "materials": {"matte": {"type": "lambert", "albedo": 0.6},
                  "glossy": {"type": "phong", "diffuse": 0.2, "specular": 0.5, "exponent": 20,
                             "variant": "normalized"}},
    "shapes": [{"type": "quad", "corner": [-2, 0, -2], "edge_u": [0, 0, 4], "edge_v": [4, 0, 0], "material": "matte"},
               {"type": "sphere", "center": [0.3, 0.4, 0], "radius": 0.4, "material": "glossy"},
               {"type": "sphere", "center": [-0.6, 0.3, 0.2], "radius": 0.3, "material": "matte"}],
    "lights": [{"type": "point", "position": [0.5, 1.5, 1], "intensity": 2},
               {"type": "spot", "position": [-1, 2, 1], "direction": [0.4, -1, -0.3], "intensity": 4,
                "cone_angle": 40, "falloff_start": 20},
               {"type": "quad", "corner": [-0.5, 2, -0.5], "edge_u": [1, 0, 0], "edge_v": [0, 0, 1], "radiance": 3},
               {"type": "directional", "direction": [0.3, -1, 0.2], "irradiance": 1.5}]})";

struct Hits {
  std::vector<Ray> rays;
  std::vector<SurfaceHit> hits;
};

Hits camera_hits(const Scene& scene) {
  Hits h;
  for (int y = 0; y < 12; ++y)
    for (int x = 0; x < 12; ++x) {
      const Ray ray = scene.camera.generate_ray(Vec2(x + 0.5f, y + 0.5f));
      if (const auto hit = scene.intersect(ray); hit && hit->bsdf) {
        h.rays.push_back(ray);
        h.hits.push_back(*hit);
      }
    }
  return h;
}

// Bitwise equal (Rgb is a Vec3).
bool same(Vec3 a, Vec3 b) { return a.x == b.x && a.y == b.y && a.z == b.z; }

TEST(DeltaLightBatch, SameSumsAndShadowRaysAsPerHit) {
  const Scene scene = scene_from_json(kDeltaScene);
  const Hits h = camera_hits(scene);
  ASSERT_GT(h.hits.size(), 60u);
  for (bool shadows : {false, true}) {
    SCOPED_TRACE(shadows ? "shadows" : "no shadows");
    DeltaLightBatch batch;
    ShadowQueue batch_queue;
    std::vector<Rgb> sums(h.hits.size(), Rgb(0.0f));
    for (size_t i = 0; i < h.hits.size(); ++i) batch.add(h.hits[i], -h.rays[i].d, uint32_t(i));
    batch.shade(scene, shadows, batch_queue, sums);
    size_t queued = 0, lit = 0;
    for (size_t i = 0; i < h.hits.size(); ++i) {
      // The per-hit path, with its own queue.
      const SurfaceHit& hit = h.hits[i];
      ShadowQueue reference_queue;
      const Frame frame = Frame::from_normal_tangent(hit.ns, hit.dpdu);
      const Rgb reference = delta_lights_radiance(scene, hit.shading_point(), frame, -h.rays[i].d, *hit.bsdf,
                                                  shadows, &reference_queue);
      EXPECT_TRUE(same(sums[i], reference)) << i;
      lit += !is_black(reference);
      // This sample's rays in the batch's queue, in their order.
      size_t k = 0;
      for (size_t j = 0; j < batch_queue.rays.size(); ++j) {
        if (batch_queue.samples[j] != i) continue;
        ASSERT_LT(k, reference_queue.rays.size()) << i;
        EXPECT_TRUE(same(batch_queue.rays[j].o, reference_queue.rays[k].o)) << i;
        EXPECT_TRUE(same(batch_queue.rays[j].d, reference_queue.rays[k].d)) << i;
        EXPECT_EQ(batch_queue.rays[j].tfar, reference_queue.rays[k].tfar) << i;
        EXPECT_TRUE(same(batch_queue.contributions[j], reference_queue.contributions[k])) << i;
        ++k;
      }
      EXPECT_EQ(k, reference_queue.rays.size()) << i;
      queued += k;
    }
    // The cases the comparison covers: lit sums without shadows, several
    // queued rays per hit with them.
    if (shadows) {
      EXPECT_GT(queued, 2 * h.hits.size());
    } else {
      EXPECT_GT(lit, h.hits.size() / 2);
    }
  }
}

TEST(LightBatch, SampleLiBatchIsSampleLi) {
  const Scene scene = scene_from_json(kDeltaScene);
  const Hits h = camera_hits(scene);
  std::vector<ShadingPoint> points;
  for (const SurfaceHit& hit : h.hits) points.push_back(hit.shading_point());
  // A receiver at the point light itself: no sample (li = 0); once inside
  // the first group of four (the point light takes four at a time), once
  // at the end.
  const ShadingPoint at_light{Vec3(0.5f, 1.5f, 1.0f), Vec3(0, 1, 0), Vec3(0, 1, 0)};
  points.insert(points.begin() + 1, at_light);
  points.push_back(at_light);
  std::vector<LightSample> out(points.size());
  for (const auto& light : scene.lights) {
    SCOPED_TRACE(light->name());
    const Vec2 u(0.3f, 0.7f);
    light->sample_li_batch(points, u, LightStrategy::Best, out);
    for (size_t i = 0; i < points.size(); ++i) {
      const auto s = light->sample_li(points[i], u, LightStrategy::Best);
      if (!s) {
        EXPECT_TRUE(is_black(out[i].li)) << i;
        continue;
      }
      EXPECT_TRUE(same(out[i].li, s->li)) << i;
      EXPECT_TRUE(same(out[i].wi, s->wi)) << i;
      EXPECT_EQ(out[i].pdf, s->pdf) << i;
      EXPECT_EQ(out[i].dist, s->dist) << i;
      EXPECT_EQ(out[i].delta, s->delta) << i;
    }
  }
}

}  // namespace
}  // namespace radiant::test
