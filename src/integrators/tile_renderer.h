// The tile renderer: draws the samples a pass asks of one tile, in rounds of
// up to four samples of each of a 16x16 tile's pixels: camera rays -> closest hits (built
// in place) -> the delta lights for all hits (one call per light) ->
// shading of the extended lights, which queues the rays it can -> the
// round's direction (BSDF) rays in one batch -> its shadow rays as 16-wide
// packets -> the film. It owns its ray, hit and queue buffers, so one per worker
// thread serves every tile without allocating after the first rounds.
#pragma once

#include "integrators/delta_lights.h"
#include "integrators/pass_plan.h"
#include "integrators/ray_queues.h"
#include "integrators/stop_policy.h"

#include <radiant/film.h>
#include <radiant/integrator.h>
#include <radiant/sampler.h>
#include <radiant/scene.h>

#include <memory>
#include <optional>
#include <vector>

namespace radiant {

class DirectIntegrator;

class TileRenderer {
 public:
  TileRenderer(const Scene& scene, const Integrator& integrator, const Sampler& prototype, const Film& film);

  // Draws the tile's pending samples until its pixels reach their
  // pass_target or `stop` says so (asked before every round); returns the
  // samples drawn.
  uint64_t render(Film& film, const TileRect& tile, StopPolicy& stop);
  // Samples that were not finite, replaced by 0 (Film::add_sample).
  uint64_t nonfinite() const { return m_nonfinite; }

 private:
  using PixelSample = PixelSampleId;
  // This round's samples; false when the tile has none pending.
  bool plan_round(const Film& film, const TileRect& tile);
  void trace_and_shade();
  // The stages of trace_and_shade.
  void shade();
  void trace_directions();
  void trace_shadows();
  void accumulate(Film& film);
  // Sample i's camera hit, or null when its ray escaped.
  const SurfaceHit* hit(size_t i) const {
    if (!m_direct) return m_li_hits[i] ? &*m_li_hits[i] : nullptr;
    return m_found[i] ? &m_hits[i] : nullptr;
  }

  const Scene& m_scene;
  const Integrator& m_integrator;
  // The integrator with a batch interface, or null (then li() per sample).
  const DirectIntegrator* m_direct;
  std::unique_ptr<Sampler> m_sampler;
  bool m_aov_albedo, m_aov_normal, m_aov_depth;
  bool m_cv_adaptive;  // samples choose their control-variate n (Film::cv_wide)
  uint64_t m_nonfinite = 0;
  std::vector<PixelSample> m_active;
  std::vector<uint32_t> m_wide;  // per active sample: the lights taking the wide control-variate n (Film::cv_wide)
  std::vector<uint32_t> m_remaining;  // plan_round: per pending pixel, samples left in the pass
  std::vector<Vec2> m_film_points;  // the camera samples' film positions (pixels)
  std::vector<Ray> m_rays;
  // The camera hits, built in place: found[i] says whether ray i hit. The
  // integrators without a batch interface take optionals (m_li_hits).
  std::vector<SurfaceHit> m_hits;
  std::vector<uint8_t> m_found;
  std::vector<std::optional<SurfaceHit>> m_li_hits;
  std::vector<Rgb> m_values;  // this round's sample of each active pixel
  std::vector<uint8_t> m_blocked;
  RayQueues m_queues;
  DeltaLightBatch m_delta;
  ShadowPackets m_delta_shadows;  // the delta lights' rays, light by light
  std::vector<RayHit> m_direction_hits;
  std::vector<Rgb> m_direction_sums;  // per sample: its direction technique's sum
};

}  // namespace radiant
