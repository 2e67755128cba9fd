// The Monte Carlo estimators of the reflectance equation at a primary hit,
//   L_o(wo) = sum_delta f L cos + int f(wo, wi) L_i(wi) cos(theta_i) dwi,
// with the integral over the extended lights estimated by
//   uniform / cosine / bsdf: directions from the hemisphere or the material,
//   light / light-area:      points on the lights (solid angle or area),
//   mis:                     both, weighted by the power heuristic (Veach 1995),
//   cv / auto:               closed-form control variates for the lights that
//                            have one at the hit (control_variates.h), mis for
//                            the others.
#pragma once

#include <radiant/integrator.h>
#include <radiant/sampling.h>

#include "integrators/control_variates.h"
#include "integrators/ray_queues.h"

#include <algorithm>
#include <optional>

namespace radiant {

class DirectIntegrator final : public Integrator {
 public:
  DirectIntegrator(const Scene& scene, const RenderOptions& options);
  Rgb li(const Ray& ray, const std::optional<SurfaceHit>& hit, Sampler& sampler) const override;

  // The tile renderer's entry points (not virtual). extended_queued is li()
  // at a hit whose delta lights were shaded already, with the round's
  // queues: shadow rays that need no more than an occlusion test go to
  // queues.shadows, and (with shadows on) direction samples to
  // queues.directions, marking the sample's direction sum. The tile renderer
  // traces both; li() is then the delta lights' sum plus the returned
  // extended part, plus the direction sum (add_direction for each queued
  // direction, in queue order), plus the contributions of the unblocked
  // shadow rays (the delta lights' first), added in that order, which is
  // li()'s own order of summation.
  Rgb extended_queued(const Ray& ray, const SurfaceHit& hit, Sampler& sampler, RayQueues& queues, Rgb delta) const;
  // Adds to `sum` what a queued direction sample from `hit` sees, its ray's
  // closest hit being `next` (raw; built further only for an emitter).
  void add_direction(const SurfaceHit& hit, const DirectionQueue::Entry& entry, const Ray& ray, const RayHit& next,
                     Rgb& sum) const;

  bool has_extended_lights() const { return !m_extended.empty(); }
  bool shadows() const { return m_options.shadows; }
  // Whether pixel samples choose their control-variate n (adaptive_cv_samples).
  bool cv_adaptive() const { return m_cv && adaptive_cv_samples(m_scene, m_options); }

  // At most how many rays one camera sample queues (each extended light's
  // light samples, twice that under a control variate; its direction
  // samples), so that the queues can be sized once; the delta lights' rays
  // (one per delta light) come on top.
  size_t max_queued_shadow_rays() const;
  size_t max_queued_direction_rays() const { return size_t(std::max(m_options.bsdf_samples, 0)); }

  // The reflected radiance at a hit (no emission), exposed for tests. With
  // `queues`, rays go there as in extended_queued, the delta lights' first.
  Rgb reflected(const SurfaceHit& hit, Vec3 wo_world, Sampler& sampler, RayQueues* queues = nullptr) const;

 private:
  // Probability of choosing extended light k in one light sample (1 with
  // LightSelection::All).
  float selection_probability(int k) const;
  // Adds the extended lights' estimate at the hit to `sum` (its delta
  // lights' radiance) and returns it.
  Rgb add_extended(const SurfaceHit& hit, const Frame& frame, Vec3 wo_world, Sampler& sampler, RayQueues* queues,
                   Rgb sum) const;
  Rgb sample_lights(const SurfaceHit& hit, const Frame& frame, Vec3 wo, Sampler& sampler, bool weighted,
                    ShadowQueue* deferred) const;
  // With `queue` (and shadows on) the directions' rays go there and the
  // returned sum is 0.
  Rgb sample_directions(const SurfaceHit& hit, const Frame& frame, Vec3 wo, Sampler& sampler, bool weighted,
                        DirectionQueue* queue) const;
  // What direction wi_world (density dir_pdf) sees past the hit when it
  // escapes: the environments, added one by one to `sum`.
  void add_environments(const SurfaceHit& hit, Vec3 wi_world, Rgb fcos, float dir_pdf, bool weighted,
                        Rgb& sum) const;
  // MIS weight of a direction found by the direction technique, which light
  // sampling would have produced with density light_pdf.
  float direction_weight(float dir_pdf, float light_pdf) const;
  // Whether light k is left to the control variates at this hit (cv, auto).
  bool by_control_variate(int k, const SurfaceHit& hit) const { return m_cv && m_cv->covers(k, hit); }
  // Whether some extended light is not (so that mis has work at this hit).
  bool needs_mis(const SurfaceHit& hit) const;
  // Emitted radiance a direction sample from `hit` sees at `next` (0 unless
  // it is an extended light's surface), MIS-weighted when `weighted`.
  Rgb emitter_seen(const SurfaceHit& hit, Vec3 wi_world, const SurfaceHit& next, float dir_pdf,
                   bool weighted) const;

  // Most emitter surfaces an unshadowed direction sample passes through.
  static constexpr int kMaxEmitterHits = 16;

  const Scene& m_scene;
  RenderOptions m_options;
  LightStrategy m_strategy;
  std::vector<int> m_extended;       // indices of the non-delta lights
  std::vector<int> m_slot_of_light;  // light index -> position in m_extended, or -1
  Distribution1D m_selection;        // over m_extended, for Uniform / Power
  std::optional<ControlVariates> m_cv;  // with cv and auto
};

}  // namespace radiant
