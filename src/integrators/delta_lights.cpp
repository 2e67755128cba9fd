#include "integrators/delta_lights.h"

#include <radiant/integrator.h>

#include <algorithm>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace radiant {

namespace {

// Scene::shadow_ray(points[k], samples[k].wi, samples[k].dist) for k <
// count, four at a time: its operations in its order (math.h's
// offset_ray_origin and max_abs_component, glm's dot and length), with
// std::max(a, b) as _mm_max_ps(b, a), which returns the same operand in
// every case (ties, signed zeros, NaN). A lane with dist = infinity takes
// the spawn ray along wi; tfar = 0 where no segment is left to test.
void shadow_rays4(const Scene& scene, const ShadingPoint* points, const LightSample* samples, size_t count,
                  ShadowRays4& out) {
#if defined(__SSE2__)
  if (count == 4) {
    __m128 p[3], ng[3], wi[3];
    for (int a = 0; a < 3; ++a) {
      p[a] = _mm_setr_ps(points[0].p[a], points[1].p[a], points[2].p[a], points[3].p[a]);
      ng[a] = _mm_setr_ps(points[0].ng[a], points[1].ng[a], points[2].ng[a], points[3].ng[a]);
      wi[a] = _mm_setr_ps(samples[0].wi[a], samples[1].wi[a], samples[2].wi[a], samples[3].wi[a]);
    }
    const __m128 dist = _mm_setr_ps(samples[0].dist, samples[1].dist, samples[2].dist, samples[3].dist);
    const __m128 zero = _mm_setzero_ps(), relative = _mm_set1_ps(kRelativeRayOffset);
    const __m128 abs_mask = _mm_castsi128_ps(_mm_set1_epi32(0x7fffffff));
    const auto dot = [](const __m128 (&a)[3], const __m128 (&b)[3]) {
      return _mm_add_ps(_mm_add_ps(_mm_mul_ps(a[0], b[0]), _mm_mul_ps(a[1], b[1])), _mm_mul_ps(a[2], b[2]));
    };
    const auto max_abs = [&](const __m128 (&v)[3]) {
      return _mm_max_ps(_mm_max_ps(_mm_and_ps(v[2], abs_mask), _mm_and_ps(v[1], abs_mask)),
                        _mm_and_ps(v[0], abs_mask));
    };
    // The origin off the surface, on wi's side.
    const __m128 front = _mm_cmpge_ps(dot(wi, ng), zero);
    const __m128 side = _mm_or_ps(_mm_and_ps(front, _mm_set1_ps(1.0f)), _mm_andnot_ps(front, _mm_set1_ps(-1.0f)));
    const __m128 offset = _mm_mul_ps(side, _mm_max_ps(_mm_mul_ps(relative, max_abs(p)), _mm_set1_ps(1e-4f)));
    __m128 o[3], target[3], to_point[3];
    for (int a = 0; a < 3; ++a) {
      o[a] = _mm_add_ps(p[a], _mm_mul_ps(offset, ng[a]));
      target[a] = _mm_add_ps(p[a], _mm_mul_ps(dist, wi[a]));
      to_point[a] = _mm_sub_ps(target[a], o[a]);
    }
    // Aimed at the point, stopping short of it.
    const __m128 length = _mm_sqrt_ps(dot(to_point, to_point));
    const __m128 margin = _mm_max_ps(_mm_mul_ps(relative, max_abs(target)), _mm_set1_ps(1e-5f));
    __m128 tfar = _mm_max_ps(zero, _mm_sub_ps(_mm_mul_ps(length, _mm_set1_ps(1.0f - 1e-4f)), margin));
    const __m128 has_length = _mm_cmpgt_ps(length, zero);
    tfar = _mm_and_ps(has_length, tfar);
    const __m128 infinite = _mm_cmpeq_ps(_mm_and_ps(dist, abs_mask), _mm_set1_ps(kInfinity));
    tfar = _mm_or_ps(_mm_and_ps(infinite, _mm_set1_ps(kInfinity)), _mm_andnot_ps(infinite, tfar));
    // Along wi itself where dist is infinite or no segment is left.
    const __m128 along_wi = _mm_or_ps(infinite, _mm_andnot_ps(has_length, _mm_castsi128_ps(_mm_set1_epi32(-1))));
    for (int a = 0; a < 3; ++a) {
      const __m128 aimed = _mm_div_ps(to_point[a], length);
      _mm_store_ps(out.o[a], o[a]);
      _mm_store_ps(out.d[a], _mm_or_ps(_mm_and_ps(along_wi, wi[a]), _mm_andnot_ps(along_wi, aimed)));
    }
    _mm_store_ps(out.tfar, tfar);
    return;
  }
#endif
  for (size_t k = 0; k < count; ++k) {
    const Ray r = scene.shadow_ray(points[k], samples[k].wi, samples[k].dist);
    for (int a = 0; a < 3; ++a) {
      out.o[a][k] = r.o[a];
      out.d[a][k] = r.d[a];
    }
    out.tfar[k] = r.tfar;
  }
}

}  // namespace

void DeltaLightBatch::reserve(size_t receivers) {
  m_points.reserve(receivers);
  m_receivers.reserve(receivers);
  m_frames.reserve(receivers);
  m_samples.reserve(receivers);
  m_shadow_rays.reserve((receivers + 3) / 4);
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
    // Every receiver's shadow ray first, in one loop whose groups do not
    // wait for each other's square roots and divisions.
    if (shadows) {
      m_shadow_rays.resize((m_receivers.size() + 3) / 4);
      for (size_t first = 0; first < m_receivers.size(); first += 4)
        shadow_rays4(scene, &m_points[first], &m_samples[first], std::min<size_t>(4, m_receivers.size() - first),
                     m_shadow_rays[first / 4]);
    }
    for (size_t first = 0; first < m_receivers.size(); first += 4) {
      const size_t count = std::min<size_t>(4, m_receivers.size() - first);
      const ShadowRays4* rays = shadows ? &m_shadow_rays[first / 4] : nullptr;
      for (size_t k = 0; k < count; ++k) {
        const size_t j = first + k;
        const LightSample& ls = m_samples[j];
        Rgb now(0.0f);
        // Below the geometric horizon nothing arrives (SPEC.md).
        if (!is_black(ls.li) && glm::dot(ls.wi, m_points[j].ng) > 0.0f) {
          float cos_wi;
          const Rgb f = reflectance(j, ls.wi, cos_wi);
          if (!is_black(f)) {
            const Rgb contribution = f * ls.li * cos_wi;
            // ShadowQueue::defer without a Ray in between: the ray goes
            // from the lanes into the queue.
            deferred.current = m_receivers[j].sample;
            if (rays && rays->tfar[k] > 0.0f) {
              Ray& r = deferred.rays.emplace_back();
              r.o = Vec3(rays->o[0][k], rays->o[1][k], rays->o[2][k]);
              r.d = Vec3(rays->d[0][k], rays->d[1][k], rays->d[2][k]);
              r.tfar = rays->tfar[k];
              deferred.contributions.push_back(contribution);
              deferred.samples.push_back(deferred.current);
            } else {
              now = contribution;
            }
          }
        }
        sums[m_receivers[j].sample] += now;
      }
    }
  }
}

}  // namespace radiant
