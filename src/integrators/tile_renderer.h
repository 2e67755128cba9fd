// The tile renderer: draws the samples a pass asks of one tile, in rounds of
// about a tile's worth of pixel samples: camera rays -> closest hits ->
// shading -> the round's shadow rays as packets -> the film. It owns its
// ray, hit and shadow buffers, so one per worker thread serves every tile
// without allocating.
#pragma once

#include "integrators/pass_plan.h"
#include "integrators/stop_policy.h"

#include <radiant/film.h>
#include <radiant/integrator.h>
#include <radiant/sampler.h>
#include <radiant/scene.h>

#include <memory>
#include <optional>
#include <vector>

namespace radiant {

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
  struct PixelSample {
    Pixel pixel;
    uint32_t index;  // the sample's number in its pixel
  };
  // This round's samples; false when the tile has none pending.
  bool plan_round(const Film& film, const TileRect& tile);
  void trace_and_shade();
  void accumulate(Film& film);

  const Scene& m_scene;
  const Integrator& m_integrator;
  std::unique_ptr<Sampler> m_sampler;
  bool m_aov_albedo, m_aov_normal, m_aov_depth;
  uint64_t m_nonfinite = 0;
  std::vector<PixelSample> m_active;
  std::vector<Ray> m_rays;
  std::vector<std::optional<SurfaceHit>> m_hits;
  std::vector<Rgb> m_values;  // this round's sample of each active pixel
  std::vector<uint8_t> m_blocked;
  DeferredShadows m_deferred;
};

}  // namespace radiant
