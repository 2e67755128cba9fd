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

// A batch's sample against sample_li's (li = 0 where it gives none).
void check_sample(const LightSample& out, const std::optional<LightSample>& s, size_t k) {
  if (!s) {
    EXPECT_TRUE(is_black(out.li)) << k;
    return;
  }
  EXPECT_TRUE(same(out.li, s->li)) << k;
  EXPECT_TRUE(same(out.wi, s->wi)) << k;
  EXPECT_EQ(out.pdf, s->pdf) << k;
  EXPECT_EQ(out.dist, s->dist) << k;
  EXPECT_EQ(out.delta, s->delta) << k;
}

TEST(DeltaLightBatch, SameSumsAndShadowRaysAsPerHit) {
  const Scene scene = scene_from_json(kDeltaScene);
  const Hits h = camera_hits(scene);
  ASSERT_GT(h.hits.size(), 60u);
  for (bool shadows : {false, true}) {
    SCOPED_TRACE(shadows ? "shadows" : "no shadows");
    DeltaLightBatch batch;
    ShadowPackets batch_queue;
    std::vector<Rgb> sums(h.hits.size(), Rgb(0.0f));
    // Some hits marked as misses: they receive nothing.
    std::vector<uint8_t> found(h.hits.size(), 1);
    for (size_t i = 3; i < found.size(); i += 7) found[i] = 0;
    batch.shade(scene, h.rays, h.hits, found, shadows, batch_queue, sums);
    size_t queued = 0, lit = 0;
    for (size_t i = 0; i < h.hits.size(); ++i) {
      if (!found[i]) {
        EXPECT_TRUE(same(sums[i], Rgb(0.0f))) << i;
        for (size_t j = 0; j < batch_queue.size(); ++j) EXPECT_NE(batch_queue.samples[j], i);
        continue;
      }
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
      for (size_t j = 0; j < batch_queue.size(); ++j) {
        if (batch_queue.samples[j] != i) continue;
        ASSERT_LT(k, reference_queue.rays.size()) << i;
        const Ray ray = batch_queue.packets[j / 16].ray(j % 16);
        EXPECT_TRUE(same(ray.o, reference_queue.rays[k].o)) << i;
        EXPECT_TRUE(same(ray.d, reference_queue.rays[k].d)) << i;
        EXPECT_EQ(ray.tfar, reference_queue.rays[k].tfar) << i;
        EXPECT_EQ(ray.tnear, reference_queue.rays[k].tnear) << i;
        EXPECT_EQ(ray.mask, reference_queue.rays[k].mask) << i;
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

// Both views of the receivers: ShadingPoints, and the hit records in place
// (receiver_points, as the tile renderer reads them), each by an index that
// skips and reorders receivers.
TEST(LightBatch, SampleLiBatchIsSampleLi) {
  const Scene scene = scene_from_json(kDeltaScene);
  Hits h = camera_hits(scene);
  std::vector<ShadingPoint> points;
  for (const SurfaceHit& hit : h.hits) points.push_back(hit.shading_point());
  // A receiver at the point light itself: no sample (li = 0); once inside
  // the first group of four (the point light takes four at a time), once
  // at the end.
  const ShadingPoint at_light{Vec3(0.5f, 1.5f, 1.0f), Vec3(0, 1, 0), Vec3(0, 1, 0)};
  points.insert(points.begin() + 1, at_light);
  points.push_back(at_light);
  SurfaceHit hit_at_light;
  hit_at_light.p = at_light.p;
  hit_at_light.ns = at_light.n;
  hit_at_light.ng = Vec3(1, 0, 0);  // differs from ns: the view must tell them apart
  h.hits.insert(h.hits.begin() + 1, hit_at_light);
  h.hits.push_back(hit_at_light);
  // Every receiver once, backwards, and every third twice.
  std::vector<uint32_t> index;
  for (size_t i = points.size(); i-- > 0;) {
    index.push_back(uint32_t(i));
    if (i % 3 == 0) index.push_back(uint32_t(i));
  }
  std::vector<LightSample> out(index.size());
  for (bool in_place : {false, true}) {
    SCOPED_TRACE(in_place ? "hit records" : "shading points");
    const ReceiverPoints view =
        in_place ? receiver_points(h.hits, index) : ReceiverPoints::of(points, index);
    for (const auto& light : scene.lights) {
      SCOPED_TRACE(light->name());
      const Vec2 u(0.3f, 0.7f);
      light->sample_li_batch(view, u, LightStrategy::Best, out);
      for (size_t k = 0; k < index.size(); ++k) {
        const size_t i = index[k];
        const ShadingPoint sp = in_place ? h.hits[i].shading_point() : points[i];
        const auto s = light->sample_li(sp, u, LightStrategy::Best);
        check_sample(out[k], s, k);
      }
    }
  }
}

}  // namespace
}  // namespace radiant::test
