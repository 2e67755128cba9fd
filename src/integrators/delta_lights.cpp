#include "integrators/delta_lights.h"

namespace radiant {

void DeltaLightBatch::reserve(size_t receivers) {
  m_points.reserve(receivers);
  m_receivers.reserve(receivers);
  m_samples.reserve(receivers);
}

void DeltaLightBatch::clear() {
  m_points.clear();
  m_receivers.clear();
}

void DeltaLightBatch::add(const SurfaceHit& hit, Vec3 wo_world, uint32_t sample) {
  Receiver r;
  r.bsdf = hit.bsdf;
  r.constant = hit.bsdf->constant_value();
  r.sample = sample;
  if (r.constant) {
    // frame.to_local(w).z is dot(w, ns) whatever the tangents.
    r.frame.n = hit.ns;
    r.wo = Vec3(0.0f, 0.0f, glm::dot(wo_world, hit.ns));
  } else {
    r.frame = Frame::from_normal_tangent(hit.ns, hit.dpdu);
    r.wo = r.frame.to_local(wo_world);
  }
  m_points.push_back(hit.shading_point());
  m_receivers.push_back(r);
}

inline Rgb DeltaLightBatch::reflectance(const Receiver& r, Vec3 wi_world, float& cos_wi) {
  if (r.constant) {
    cos_wi = glm::dot(wi_world, r.frame.n);
    return r.wo.z > 0.0f && cos_wi > 0.0f ? *r.constant : Rgb(0.0f);
  }
  const Vec3 wi = r.frame.to_local(wi_world);
  cos_wi = wi.z;
  return r.bsdf->eval(r.wo, wi);
}

void DeltaLightBatch::shade(const Scene& scene, bool shadows, ShadowQueue& deferred, std::span<Rgb> sums) {
  m_samples.resize(m_points.size());
  for (const auto& light : scene.lights) {
    if (!light->is_delta()) continue;
    // One call for the round (a delta light ignores u).
    light->sample_li_batch(m_points, Vec2(0.5f), LightStrategy::Best, m_samples);
    for (size_t j = 0; j < m_receivers.size(); ++j) {
      const Receiver& r = m_receivers[j];
      const LightSample& ls = m_samples[j];
      const ShadingPoint& sp = m_points[j];
      Rgb now(0.0f);
      // Below the geometric horizon nothing arrives (SPEC.md).
      if (!is_black(ls.li) && glm::dot(ls.wi, sp.ng) > 0.0f) {
        float cos_wi;
        const Rgb f = reflectance(r, ls.wi, cos_wi);
        if (!is_black(f)) {
          const Rgb contribution = f * ls.li * cos_wi;
          now = contribution;
          if (shadows) {
            const Ray ray = scene.shadow_ray(sp, ls.wi, ls.dist);
            // No segment left to test counts as visible (visible_now).
            if (ray.tfar > ray.tnear) {
              deferred.current = r.sample;
              deferred.add(ray, contribution);
              now = Rgb(0.0f);
            }
          }
        }
      }
      sums[r.sample] += now;
    }
  }
}

}  // namespace radiant
