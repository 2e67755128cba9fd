#include "integrators/delta_lights.h"

#include <radiant/integrator.h>

namespace radiant {

void DeltaLightBatch::reserve(size_t receivers) {
  m_points.reserve(receivers);
  m_receivers.reserve(receivers);
  m_frames.reserve(receivers);
  m_samples.reserve(receivers);
}

void DeltaLightBatch::clear() {
  m_points.clear();
  m_receivers.clear();
  m_frames.clear();
}

void DeltaLightBatch::add(const SurfaceHit& hit, Vec3 wo_world, uint32_t sample) {
  if (hit.bsdf != m_last_bsdf) {
    m_last_bsdf = hit.bsdf;
    m_last_constant = hit.bsdf->constant_value();
  }
  Receiver& r = m_receivers.emplace_back();
  r.sample = sample;
  if (m_last_constant) {
    // frame.to_local(w).z is dot(w, ns) whatever the tangents.
    r.bsdf = nullptr;
    r.constant = *m_last_constant;
    r.wo = Vec3(0.0f, 0.0f, glm::dot(wo_world, hit.ns));
  } else {
    r.bsdf = hit.bsdf;
    r.frame = static_cast<uint32_t>(m_frames.size());
    const Frame& frame = m_frames.emplace_back(Frame::from_normal_tangent(hit.ns, hit.dpdu));
    r.wo = frame.to_local(wo_world);
  }
  m_points.push_back(hit.shading_point());
}

inline Rgb DeltaLightBatch::reflectance(size_t j, Vec3 wi_world, float& cos_wi) const {
  const Receiver& r = m_receivers[j];
  if (!r.bsdf) {
    cos_wi = glm::dot(wi_world, m_points[j].n);
    return r.wo.z > 0.0f && cos_wi > 0.0f ? r.constant : Rgb(0.0f);
  }
  const Vec3 wi = m_frames[r.frame].to_local(wi_world);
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
      const LightSample& ls = m_samples[j];
      const ShadingPoint& sp = m_points[j];
      Rgb now(0.0f);
      // Below the geometric horizon nothing arrives (SPEC.md).
      if (!is_black(ls.li) && glm::dot(ls.wi, sp.ng) > 0.0f) {
        float cos_wi;
        const Rgb f = reflectance(j, ls.wi, cos_wi);
        if (!is_black(f)) {
          const Rgb contribution = f * ls.li * cos_wi;
          // visible_now() without its call: the ray goes from registers
          // into the queue.
          deferred.current = m_receivers[j].sample;
          if (!shadows || !deferred.defer(scene.shadow_ray(sp, ls.wi, ls.dist), contribution)) now = contribution;
        }
      }
      sums[m_receivers[j].sample] += now;
    }
  }
}

}  // namespace radiant
