// The render loop: camera samples -> Embree (a tile at a time) -> integrator
// -> per-pixel statistics in a Film. A render runs in passes; every pixel
// draws its samples in index order from its own count, so where a render
// stops, pauses for a checkpoint or resumes never changes a pixel's samples
// (docs/long_renders.md).
#pragma once

#include <radiant/film.h>
#include <radiant/integrator.h>
#include <radiant/scene.h>

#include <atomic>
#include <functional>
#include <string>
#include <vector>

namespace radiant {

class PassExecutor;  // integrators/pass_executor.h

struct RenderStats {
  double seconds = 0.0;                 // rendering only, not loading
  double mean_relative_stderr = 0.0;    // Film::mean_relative_error() at the end
  uint64_t camera_samples = 0;          // drawn by this run
  // Rays traced by this render: camera rays, shadow rays (any-hit queries)
  // and the other closest-hit rays (BSDF and direction samples, the shadow
  // test's grazing rescue). Counted by the EmbreeScene, so a second render
  // of the same scene running at the same time would be counted in both.
  uint64_t camera_rays = 0;
  uint64_t shadow_rays = 0;
  uint64_t bsdf_rays = 0;
  uint64_t nonfinite_samples = 0;       // drawn by this run, replaced by 0
  uint64_t rays() const { return camera_rays + shadow_rays + bsdf_rays; }
};

// Why a render ended.
enum class RenderEnd {
  Complete,     // every pixel has its samples (or, adaptive, the target error is reached)
  TimeLimit,    // --time-limit
  Interrupted,  // RenderControl::interrupt was set
};
std::string to_string(RenderEnd end);

// Progressive rendering, adaptive sampling and checkpoints. The default is a
// plain render: every pixel gets options.spp samples.
struct RenderControl {
  // Stop once this many seconds of rendering have passed (0: no limit), but
  // not before every pixel has one sample.
  double time_limit_seconds = 0.0;
  // Adaptive sampling: stop once Film::mean_relative_error() <= target_error
  // (0: off). Every pixel first gets min(min_spp, options.spp) samples; then,
  // pass after pass, each pixel whose own relative error is above the target
  // gets a quarter more samples (at least min_spp), up to options.spp.
  double target_error = 0.0;
  int min_spp = 16;
  // Calls `checkpoint` with the film so far about every this many seconds
  // (0: never). The render pauses between sample passes of its tiles for it.
  double checkpoint_seconds = 0.0;
  std::function<void(const Film&)> checkpoint;
  // Set from another thread (a signal) to stop at the next sample of every tile.
  const std::atomic<bool>* interrupt = nullptr;
  // Called with the fraction done and the samples drawn so far by this
  // render, from worker threads, serialised.
  std::function<void(double, uint64_t)> progress;
  // Who renders the tiles of each pass (radiant-mpi); null: this process's
  // threads. The pixels do not depend on it.
  PassExecutor* executor = nullptr;
};

struct RenderResult {
  Film film;
  RenderEnd end = RenderEnd::Complete;
  RenderStats stats;
};

// Renders the scene into `film` (a fresh Film, or one read back from a
// checkpoint: its pixels continue from their counts).
RenderResult render_film(const Scene& scene, const RenderOptions& options, Film film, const RenderControl& control = {});

// The header of an image rendered with these options (spp, estimator, ...,
// render time, mean relative stderr, rays): what the EXR records.
std::map<std::string, std::string> render_metadata(const Scene& scene, const RenderOptions& options,
                                                   const Film& film, RenderEnd end, const RenderStats& stats);

// What a render with these options should warn about before it starts, one
// line each (without "warning: "): the stand-ins a classic mode uses for
// extended lights (docs/shading_modes.md), a scene without any light.
std::vector<std::string> render_warnings(const Scene& scene, const RenderOptions& options);

// A plain render: every pixel gets options.spp samples. The result has
// channels R, G, B and the requested AOVs, and metadata for the EXR header.
Image render(const Scene& scene, const RenderOptions& options, const std::vector<std::string>& aovs,
             RenderStats* stats = nullptr, const std::function<void(double)>& progress = {});

}  // namespace radiant
