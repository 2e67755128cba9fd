// The tile loop: camera samples -> Embree (a tile at a time) -> integrator
// -> per-pixel statistics -> an Image with its header metadata.
#pragma once

#include <radiant/film.h>
#include <radiant/integrator.h>
#include <radiant/scene.h>

#include <functional>
#include <string>
#include <vector>

namespace radiant {

// AOVs a render can add (SPEC.md --aov): "albedo", "normal", "depth", "stderr".
std::vector<std::string> parse_aov_list(const std::string& list);

struct RenderStats {
  double seconds = 0.0;                 // rendering only, not loading
  double mean_relative_stderr = 0.0;    // mean of luminance(stderr) / luminance(mean) over pixels with mean luminance > 1e-6
  uint64_t camera_samples = 0;
  // Rays traced by this render: camera rays, shadow rays (any-hit queries)
  // and the other closest-hit rays (BSDF and direction samples, the shadow
  // test's grazing rescue). Counted by the EmbreeScene, so a second render
  // of the same scene running at the same time would be counted in both.
  uint64_t camera_rays = 0;
  uint64_t shadow_rays = 0;
  uint64_t bsdf_rays = 0;
  uint64_t rays() const { return camera_rays + shadow_rays + bsdf_rays; }
};

// Renders the scene. The result has channels R, G, B and the requested AOVs,
// and metadata for the EXR header. `progress`, if set, is called with the
// fraction done (from worker threads, serialised).
Image render(const Scene& scene, const RenderOptions& options, const std::vector<std::string>& aovs,
             RenderStats* stats = nullptr, const std::function<void(double)>& progress = {});

}  // namespace radiant
