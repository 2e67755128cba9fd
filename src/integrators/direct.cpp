#include "integrators/direct.h"

namespace radiant {

DirectIntegrator::DirectIntegrator(const Scene& scene, const RenderOptions& options)
    : m_scene(scene),
      m_options(options),
      m_strategy(options.estimator == Estimator::LightArea ? LightStrategy::Area : LightStrategy::Best) {
  m_slot_of_light.assign(scene.lights.size(), -1);
  std::vector<float> weights;
  for (size_t i = 0; i < scene.lights.size(); ++i) {
    if (scene.lights[i]->is_delta()) continue;
    m_slot_of_light[i] = static_cast<int>(m_extended.size());
    m_extended.push_back(static_cast<int>(i));
    weights.push_back(options.light_selection == LightSelection::Power ? scene.lights[i]->power() : 1.0f);
  }
  if (!weights.empty()) m_selection = Distribution1D(weights);
  if (options.estimator == Estimator::Cv || options.estimator == Estimator::Auto) m_cv.emplace(scene, options);
}

size_t DirectIntegrator::max_queued_shadow_rays() const {
  // A reserve per light: twice mis's light samples, or the control variate's n.
  const int cv = m_cv ? control_variate_samples_wide(m_scene, m_options) : 0;
  return m_extended.size() * size_t(std::max(2 * std::max(m_options.light_samples, 0), cv));
}

bool DirectIntegrator::needs_mis(const SurfaceHit& hit) const {
  for (int k : m_extended)
    if (!by_control_variate(k, hit)) return true;
  return false;
}

float DirectIntegrator::selection_probability(int k) const {
  if (m_options.light_selection == LightSelection::All) return 1.0f;
  return m_selection.probability(m_slot_of_light[k]);
}

Rgb DirectIntegrator::li(const Ray& ray, const std::optional<SurfaceHit>& hit, Sampler& sampler) const {
  if (!hit || !hit->bsdf) return emitted_radiance(m_scene, ray, hit);
  return reflected(*hit, -ray.d, sampler);
}

Rgb DirectIntegrator::reflected(const SurfaceHit& hit, Vec3 wo_world, Sampler& sampler, RayQueues* queues) const {
  ShadowQueue* deferred = queues ? &queues->shadows : nullptr;
  const Frame frame = Frame::from_normal_tangent(hit.ns, hit.dpdu);
  const Rgb sum =
      delta_lights_radiance(m_scene, hit.shading_point(), frame, wo_world, *hit.bsdf, m_options.shadows, deferred);
  return add_extended(hit, frame, wo_world, sampler, queues, sum);
}

Rgb DirectIntegrator::extended_queued(const Ray& ray, const SurfaceHit& hit, Sampler& sampler, RayQueues& queues,
                                      Rgb delta) const {
  if (m_extended.empty()) return delta;
  return add_extended(hit, Frame::from_normal_tangent(hit.ns, hit.dpdu), -ray.d, sampler, &queues, delta);
}

Rgb DirectIntegrator::add_extended(const SurfaceHit& hit, const Frame& frame, Vec3 wo_world, Sampler& sampler,
                                   RayQueues* queues, Rgb sum) const {
  ShadowQueue* deferred = queues ? &queues->shadows : nullptr;
  DirectionQueue* directions = queues ? &queues->directions : nullptr;
  const Vec3 wo = frame.to_local(wo_world);
  if (m_extended.empty() || wo.z <= 0.0f) return sum;
  switch (m_options.estimator) {
    case Estimator::Uniform:
    case Estimator::Cosine:
    case Estimator::Bsdf: sum += sample_directions(hit, frame, wo, sampler, false, directions); break;
    case Estimator::Light:
    case Estimator::LightArea: sum += sample_lights(hit, frame, wo, sampler, false, deferred); break;
    case Estimator::Mis:
      sum += sample_lights(hit, frame, wo, sampler, true, deferred);
      sum += sample_directions(hit, frame, wo, sampler, true, directions);
      break;
    case Estimator::Cv:
    case Estimator::Auto:
      sum += m_cv->estimate(hit, frame, wo, wo_world, sampler, deferred);
      if (!needs_mis(hit)) break;
      sum += sample_lights(hit, frame, wo, sampler, true, deferred);
      sum += sample_directions(hit, frame, wo, sampler, true, directions);
      break;
    case Estimator::Analytic: break;  // handled by its own integrator
  }
  return sum;
}

Rgb DirectIntegrator::sample_lights(const SurfaceHit& hit, const Frame& frame, Vec3 wo, Sampler& sampler,
                                    bool weighted, ShadowQueue* deferred) const {
  const int n = m_options.light_samples;
  if (n <= 0) return Rgb(0.0f);
  const ShadingPoint sp = hit.shading_point();
  const bool all = m_options.light_selection == LightSelection::All;
  const int rounds = all ? static_cast<int>(m_extended.size()) : 1;
  Rgb sum(0.0f);
  for (int r = 0; r < rounds; ++r) {
    for (int j = 0; j < n; ++j) {
      // Choose the light.
      int k;
      float p_select = 1.0f;
      if (all) {
        k = m_extended[r];
      } else if (m_extended.size() == 1) {
        // One light: a certain choice. Its dimension is skipped, not drawn
        // (the same dimensions after it, the same probability as drawn).
        sampler.skip(1);
        k = m_extended[0];
        p_select = m_selection.probability(0);
      } else {
        k = m_extended[m_selection.sample_discrete(sampler.get_1d(), &p_select)];
      }
      if (by_control_variate(k, hit)) continue;
      const Vec2 u = sampler.get_2d();
      // Sample it and weigh the sample.
      const auto ls = m_scene.lights[k]->sample_li(sp, u, m_strategy);
      if (!ls || !(ls->pdf > 0.0f) || is_black(ls->li)) continue;
      const Vec3 wi_world = load_vec3(ls->wi);
      if (glm::dot(wi_world, sp.ng) <= 0.0f) continue;
      const Vec3 wi = frame.to_local(wi_world);
      const Rgb f = hit.bsdf->eval(wo, wi) * wi.z;
      if (is_black(f)) continue;
      // The sample's weight.
      const float light_pdf = p_select * ls->pdf;
      float w = 1.0f;
      if (weighted && m_options.bsdf_samples > 0) {
        w = power_heuristic(float(n), light_pdf, float(m_options.bsdf_samples), hit.bsdf->pdf(wo, wi));
      }
      const Rgb contribution = f * ls->li * (w / (light_pdf * float(n)));
      // Its shadow ray: deferred when occlusion alone decides (the light
      // cannot stand in its own way), else traced here.
      if (m_options.shadows) {
        const bool now = deferred && !m_scene.lights[k]->can_occlude_own_samples()
                             ? visible_now(m_scene, sp, wi_world, ls->dist, contribution, deferred)
                             : light_sample_visible(m_scene, sp, *ls, k);
        if (!now) continue;
      }
      sum += contribution;
    }
  }
  return sum;
}

Rgb DirectIntegrator::emitter_seen(const SurfaceHit& hit, Vec3 wi_world, const SurfaceHit& next, float dir_pdf,
                                   bool weighted) const {
  if (next.light < 0 || m_slot_of_light[next.light] < 0 || by_control_variate(next.light, hit)) return Rgb(0.0f);
  const ShadingPoint sp = hit.shading_point();
  const Light& light = *m_scene.lights[next.light];
  LightHit lh = next.light_hit();
  lh.dist = glm::distance(sp.p, next.p);
  const Rgb le = light.le(wi_world, lh);
  if (is_black(le)) return Rgb(0.0f);
  if (!weighted) return le;
  return le * direction_weight(dir_pdf, selection_probability(next.light) * light.pdf_li(sp, wi_world, lh, m_strategy));
}

float DirectIntegrator::direction_weight(float dir_pdf, float light_pdf) const {
  if (m_options.light_samples <= 0) return 1.0f;
  return power_heuristic(float(m_options.bsdf_samples), dir_pdf, float(m_options.light_samples), light_pdf);
}

Rgb DirectIntegrator::sample_directions(const SurfaceHit& hit, const Frame& frame, Vec3 wo, Sampler& sampler,
                                        bool weighted, DirectionQueue* queue) const {
  const int n = m_options.bsdf_samples;
  if (n <= 0) return Rgb(0.0f);
  const ShadingPoint sp = hit.shading_point();
  // With shadows, a direction sees the first surface along it, which the
  // tile renderer traces for the round (add_direction finishes it).
  if (queue && m_options.shadows) queue->has_sum[queue->current] = 1;
  else queue = nullptr;
  Rgb sum(0.0f);
  for (int j = 0; j < n; ++j) {
    // Draw a direction from the technique the estimator names.
    const float u_lobe = sampler.get_1d();
    const Vec2 u = sampler.get_2d();
    Vec3 wi;
    Rgb f;
    float pdf;
    if (m_options.estimator == Estimator::Uniform) {
      wi = square_to_uniform_hemisphere(u);
      pdf = uniform_hemisphere_pdf(wi);
      f = hit.bsdf->eval(wo, wi);
    } else if (m_options.estimator == Estimator::Cosine) {
      wi = square_to_cosine_hemisphere(u);
      pdf = cosine_hemisphere_pdf(wi);
      f = hit.bsdf->eval(wo, wi);
    } else {
      const auto bs = hit.bsdf->sample(wo, u_lobe, u);
      if (!bs) continue;
      wi = bs->wi;
      pdf = bs->pdf;
      f = bs->f;
    }
    if (!(pdf > 0.0f) || wi.z <= 0.0f || is_black(f)) continue;
    const Vec3 wi_world = frame.to_world(wi);
    if (glm::dot(wi_world, sp.ng) <= 0.0f) continue;
    const Rgb fcos = f * (wi.z / (pdf * float(n)));

    // What the direction sees. With shadows, the first surface along it: an
    // emitter's, or nothing and then the environments. Without shadows,
    // light sampling ignores every occluder, emitters included, so the
    // direction must count every emitter along the ray (emitter-masked rays,
    // hit after hit) and the environments behind them; otherwise the two
    // techniques would integrate different functions and MIS would be biased.
    Ray ray = m_scene.spawn_ray(sp, wi_world);
    if (queue) {
      queue->add(ray, DirectionQueue::Entry{fcos, wi_world, pdf, queue->current, weighted});
      continue;
    }
    bool escaped = true;
    if (m_options.shadows) {
      if (const auto next = m_scene.intersect(ray)) {
        escaped = false;
        sum += fcos * emitter_seen(hit, wi_world, *next, pdf, weighted);
      }
    } else {
      ray.mask = kMaskEmitter;
      for (int k = 0; k < kMaxEmitterHits; ++k) {
        const auto next = m_scene.intersect(ray);
        if (!next) break;
        sum += fcos * emitter_seen(hit, wi_world, *next, pdf, weighted);
        // Past this hit by more than its round-off (which grows with the
        // coordinates' magnitude, math.h ray_offset_scale).
        ray.tnear = next->t * (1.0f + 1e-5f) + 1e-6f + kRelativeRayOffset * max_abs_component(next->p);
      }
    }
    if (escaped) add_environments(hit, wi_world, fcos, pdf, weighted, sum);
  }
  return sum;
}

void DirectIntegrator::add_environments(const SurfaceHit& hit, Vec3 wi_world, Rgb fcos, float dir_pdf, bool weighted,
                                        Rgb& sum) const {
  const ShadingPoint sp = hit.shading_point();
  for (int k : m_scene.environment_lights()) {
    if (by_control_variate(k, hit)) continue;
    const Light& light = *m_scene.lights[k];
    const Rgb le = light.le(wi_world, LightHit{});
    if (is_black(le)) continue;
    float w = 1.0f;
    if (weighted) w = direction_weight(dir_pdf, selection_probability(k) * light.pdf_li(sp, wi_world, LightHit{}, m_strategy));
    sum += fcos * le * w;
  }
}

void DirectIntegrator::add_direction(const SurfaceHit& hit, const DirectionQueue::Entry& e, const Ray& ray,
                                     const RayHit& next, Rgb& sum) const {
  if (!next.hit()) {
    add_environments(hit, e.wi_world, e.fcos, e.pdf, e.weighted, sum);
    return;
  }
  // Only an extended light's surface adds anything; the hit record is built
  // for those alone (emitter_seen would return 0 for the others).
  const int light = m_scene.light_of(next);
  const bool emitter = light >= 0 && m_slot_of_light[light] >= 0 && !by_control_variate(light, hit);
  sum += e.fcos * (emitter ? emitter_seen(hit, e.wi_world, m_scene.surface_hit(ray, next), e.pdf, e.weighted)
                           : Rgb(0.0f));
}

}  // namespace radiant
