// A render that nothing can look at before it ends takes one pass to its
// cap (pass_plan.h, film_unobserved); one that a signal flag, a checkpoint
// timer or a time limit could stop takes the passes 1, 2, 4, ...; both
// give the same film bit for bit, under every estimator and sampler and at
// any thread count: each pixel draws its samples in index order, however
// the rounds fall.
#include <radiant/render.h>

#include "support/scene_support.h"

#include <gtest/gtest.h>

#include <atomic>
#include <bit>

namespace radiant::test {
namespace {

// A quad light (auto's adaptive control variates, mis), a point light (the
// delta batch), a Lambert floor and a glossy sphere casting shadows.
constexpr const char* kRoom = R"({
  "camera": {"position": [0, 1, 3], "look_at": [0, 0.6, 0], "fov_y": 50, "resolution": [20, 18]},
  "materials": {"white": {"type": "lambert", "albedo": 0.7},
                "gloss": {"type": "phong", "diffuse": 0.2, "specular": 0.5, "exponent": 60}},
  "shapes": [{"type": "quad", "corner": [-2, 0, -2], "edge_u": [0, 0, 4], "edge_v": [4, 0, 0], "material": "white"},
             {"type": "sphere", "center": [0.3, 0.5, 0], "radius": 0.45, "material": "gloss"}],
  "lights": [{"type": "quad", "corner": [-0.4, 2, -0.4], "edge_u": [0.8, 0, 0], "edge_v": [0, 0, 0.8], "radiance": 6},
             {"type": "point", "position": [1, 1.5, 1], "intensity": 2}]
})";

uint64_t bits(double v) { return std::bit_cast<uint64_t>(v); }

// Counts the pixels whose state differs in any bit.
size_t differing_pixels(const Film& a, const Film& b) {
  size_t differ = 0;
  for (size_t i = 0; i < a.pixel_count(); ++i) {
    const PixelStats &p = a.pixel(i).radiance, &q = b.pixel(i).radiance;
    bool same = p.n == q.n && a.extras(i).cv_seen == b.extras(i).cv_seen;
    for (int c = 0; c < 3; ++c) same = same && bits(p.mean[c]) == bits(q.mean[c]) && bits(p.m2[c]) == bits(q.m2[c]);
    for (int r = 0; r < a.replicates() && a.replicates() > 1; ++r)
      for (int c = 0; c < 3; ++c) same = same && bits(a.replicate_sum(i, r)[c]) == bits(b.replicate_sum(i, r)[c]);
    differ += same ? 0 : 1;
  }
  return differ;
}

TEST(OnePass, AnUnobservedRenderGivesThePassedRendersPixels) {
  const Scene scene = scene_from_json(kRoom);
  const std::atomic<bool> never{false};
  RenderControl watched;  // a flag that is never set: the passes 1, 2, 4, ...
  watched.interrupt = &never;
  for (Estimator e : {Estimator::Auto, Estimator::Mis, Estimator::Light})
    for (SamplerType s : {SamplerType::Sobol, SamplerType::Stratified, SamplerType::Independent})
      for (int threads : {1, 2})
        for (int spp : {8, 13}) {
          RenderOptions o;
          o.estimator = e;
          o.sampler = s;
          o.threads = threads;
          o.spp = spp;
          o.seed = 5;
          const auto film = [&scene, &o] {
            return Film(scene.camera.width(), scene.camera.height(), {}, effective_replicates(o.sampler, o.replicates));
          };
          const RenderResult one = render_film(scene, o, film());
          const RenderResult passes = render_film(scene, o, film(), watched);
          EXPECT_EQ(one.film.total_samples(), uint64_t(spp) * one.film.pixel_count());
          EXPECT_EQ(differing_pixels(one.film, passes.film), 0u)
              << to_string(e) << " " << to_string(s) << " threads " << threads << " spp " << spp;
        }
}

}  // namespace
}  // namespace radiant::test
