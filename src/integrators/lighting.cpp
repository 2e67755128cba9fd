// Pieces every shading mode shares: exact delta lights and directly seen
// emission.
#include <radiant/integrator.h>

#include "integrators/ray_queues.h"

namespace radiant {

bool visible_now(const Scene& scene, const ShadingPoint& sp, const Vec3& wi, float dist, const Rgb& contribution,
                 ShadowQueue* deferred) {
  if (!deferred) return !scene.occluded(sp, wi, dist);
  return !deferred->defer(scene.shadow_ray(sp, wi, dist), contribution);
}

bool light_sample_visible(const Scene& scene, const ShadingPoint& sp, const LightSample& ls, int light) {
  if (!scene.occluded(sp, ls.wi, ls.dist)) return true;
  if (std::isinf(ls.dist) || !scene.lights[light]->can_occlude_own_samples()) return false;
  // The any-hit query stops a relative margin short of the sampled point, but
  // a ray grazing the light's own surface (near a sphere's silhouette) can
  // meet it earlier than that: the sample is still visible when the first
  // surface along wi is that light, at the sampled distance.
  const auto first = scene.intersect(scene.spawn_ray(sp, ls.wi));
  if (!first || first->light != light) return !first;
  return std::abs(glm::distance(sp.p, first->p) - ls.dist) <= 1e-2f * ls.dist;
}

Rgb delta_lights_radiance(const Scene& scene, const ShadingPoint& sp, const Frame& frame, Vec3 wo_world,
                          const Bsdf& bsdf, bool shadows, ShadowQueue* deferred) {
  Rgb sum(0.0f);
  const Vec3 wo = frame.to_local(wo_world);
  for (const auto& light : scene.lights) {
    if (light->is_delta()) sum += delta_light_radiance(scene, *light, sp, frame, wo, bsdf, shadows, deferred);
  }
  return sum;
}

Rgb delta_light_radiance(const Scene& scene, const Light& light, const ShadingPoint& sp, const Frame& frame, Vec3 wo,
                         const Bsdf& bsdf, bool shadows, ShadowQueue* deferred) {
  const auto ls = light.sample_li(sp, Vec2(0.5f), LightStrategy::Best);
  if (!ls || is_black(ls->li)) return Rgb(0.0f);
  // Below the geometric horizon nothing arrives (SPEC.md).
  if (glm::dot(ls->wi, sp.ng) <= 0.0f) return Rgb(0.0f);
  const Vec3 wi = frame.to_local(ls->wi);
  const Rgb f = bsdf.eval(wo, wi);
  if (is_black(f)) return Rgb(0.0f);
  const Rgb contribution = f * ls->li * wi.z;
  if (shadows && !visible_now(scene, sp, ls->wi, ls->dist, contribution, deferred)) return Rgb(0.0f);
  return contribution;
}

Rgb emitted_radiance(const Scene& scene, const Ray& ray, const std::optional<SurfaceHit>& hit) {
  return emitted_radiance(scene, ray, hit ? &*hit : nullptr);
}

Rgb emitted_radiance(const Scene& scene, const Ray& ray, const SurfaceHit* hit) {
  if (hit) {
    if (hit->light < 0) return Rgb(0.0f);
    return scene.lights[hit->light]->le(ray.d, hit->light_hit());
  }
  Rgb sum(0.0f);
  for (int k : scene.environment_lights()) sum += scene.lights[k]->le(ray.d, LightHit{});
  return sum;
}

}  // namespace radiant
