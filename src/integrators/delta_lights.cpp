#include "integrators/delta_lights.h"

#include <radiant/integrator.h>

namespace radiant {

void DeltaLightBatch::reserve(size_t receivers) {
  m_receivers.reserve(receivers);
  m_frame_of.reserve(receivers);
  m_frames.reserve(receivers);
  m_samples.reserve(receivers);
}

void DeltaLightBatch::gather(std::span<const Ray> rays, std::span<const SurfaceHit> hits,
                             std::span<const uint8_t> found) {
  m_receivers.clear();
  m_frame_of.clear();
  m_frames.clear();
  for (size_t i = 0; i < hits.size(); ++i) {
    if (!found[i] || !hits[i].bsdf) continue;
    const SurfaceHit& h = hits[i];
    m_receivers.push_back(static_cast<uint32_t>(i));
    if (constant_of(h.bsdf)) {
      m_frame_of.push_back(kConstant);
      continue;
    }
    m_frame_of.push_back(static_cast<uint32_t>(m_frames.size()));
    Framed& f = m_frames.emplace_back();
    f.frame = Frame::from_normal_tangent(h.ns, h.dpdu);
    f.wo = f.frame.to_local(-rays[i].d);
  }
}

void DeltaLightBatch::shade(const Scene& scene, std::span<const Ray> rays, std::span<const SurfaceHit> hits,
                            std::span<const uint8_t> found, bool shadows, ShadowPackets& deferred,
                            std::span<Rgb> sums) {
  gather(rays, hits, found);
  const size_t n = m_receivers.size();
  m_samples.resize(n);
  const ReceiverPoints points = receiver_points(hits, m_receivers);
  // The loop reads and writes through local pointers: the compiler cannot
  // tell the members from what the loop writes, and would reload them.
  const uint32_t* receivers = m_receivers.data();
  const uint32_t* frame_of = m_frame_of.data();
  const LightSample* samples = m_samples.data();
  for (const auto& light : scene.lights) {
    if (!light->is_delta()) continue;
    // One call for the round (a delta light ignores u).
    light->sample_li_batch(points, Vec2(0.5f), LightStrategy::Best, m_samples);
    deferred.make_room(n);
    for (size_t j = 0; j < n; ++j) {
      const LightSample& ls = samples[j];
      const uint32_t i = receivers[j];
      const SurfaceHit& h = hits[i];
      // Below the geometric horizon nothing arrives (SPEC.md).
      if (is_black(ls.li) || !(glm::dot(ls.wi, h.ng) > 0.0f)) continue;
      // f and the cosine: for a constant material frame.to_local(w).z is
      // dot(w, ns) whatever the tangents.
      Rgb f(0.0f);
      float cos_wi;
      if (frame_of[j] == kConstant) {
        cos_wi = glm::dot(ls.wi, h.ns);
        if (glm::dot(-rays[i].d, h.ns) > 0.0f && cos_wi > 0.0f) f = *constant_of(h.bsdf);
      } else {
        const Framed& fr = m_frames[frame_of[j]];
        const Vec3 wi = fr.frame.to_local(ls.wi);
        cos_wi = wi.z;
        f = h.bsdf->eval(fr.wo, wi);
      }
      if (is_black(f)) continue;
      const Rgb contribution = f * ls.li * cos_wi;
      // visible_now() without its call: the ray goes from registers into
      // its packet.
      if (shadows) {
        const Ray ray = scene.shadow_ray({h.p, h.ns, h.ng}, ls.wi, ls.dist);
        if (ray.tfar > ray.tnear) {
          deferred.add(ray, contribution, i);
          continue;
        }
      }
      sums[i] += contribution;
    }
  }
}

}  // namespace radiant
