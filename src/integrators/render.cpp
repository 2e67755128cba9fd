#include <radiant/error.h>
#include <radiant/render.h>

#include "integrators/classic.h"
#include "integrators/control_variates.h"
#include "integrators/pass_executor.h"
#include "integrators/pass_plan.h"
#include "integrators/stop_policy.h"
#include "integrators/tile_renderer.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <mutex>
#include <sstream>

namespace radiant {

std::string to_string(RenderEnd end) {
  switch (end) {
    case RenderEnd::Complete: return "complete";
    case RenderEnd::TimeLimit: return "time_limit";
    case RenderEnd::Interrupted: return "interrupted";
  }
  return "complete";
}

namespace {

std::string format_double(double v) {
  std::ostringstream os;
  os.precision(9);
  os << v;
  return os.str();
}

// The progress callback's fraction: samples drawn of those planned, or the
// share of the time limit, or of the error target, whichever is furthest.
class ProgressReport {
 public:
  ProgressReport(const Film& film, const RenderOptions& options, const RenderControl& control, const StopPolicy& stop)
      : m_control(control),
        m_stop(stop),
        m_planned(uint64_t(film.held_count()) * uint64_t(options.spp)),
        // (Only a progress callback reads it: no sweep of the film without one.)
        m_at_start(control.progress ? film.total_samples() : 0) {}

  // Adaptive: (target / error)^2, the share of the samples still to come.
  void begin_pass(const Film& film) {
    if (m_control.target_error <= 0.0) return;
    const double e = film.mean_relative_error();
    m_error_progress = e > 0.0 ? std::min(1.0, std::pow(m_control.target_error / e, 2.0)) : 0.0;
  }
  void add(uint64_t drawn) {
    const uint64_t done = m_drawn.fetch_add(drawn) + drawn;
    if (!m_control.progress) return;
    double fraction = m_planned ? double(m_at_start + done) / double(m_planned) : 1.0;
    if (m_control.time_limit_seconds > 0.0)
      fraction = std::max(fraction, m_stop.elapsed() / m_control.time_limit_seconds);
    fraction = std::min(1.0, std::max(fraction, m_error_progress));
    std::lock_guard lock(m_mutex);
    m_control.progress(fraction, done);
  }
  uint64_t drawn() const { return m_drawn.load(); }

 private:
  const RenderControl& m_control;
  const StopPolicy& m_stop;
  const uint64_t m_planned, m_at_start;
  double m_error_progress = 0.0;
  std::atomic<uint64_t> m_drawn{0};
  std::mutex m_mutex;
};

void check_film(const Scene& scene, const RenderOptions& options, const Film& film) {
  if (film.width() != scene.camera.width() || film.height() != scene.camera.height())
    throw RenderError("render: the film is " + std::to_string(film.width()) + "x" + std::to_string(film.height()) +
                      ", the camera " + std::to_string(scene.camera.width()) + "x" +
                      std::to_string(scene.camera.height()));
  if (film.replicates() != effective_replicates(options.sampler, options.replicates))
    throw RenderError("render: the film has " + std::to_string(film.replicates()) + " replicates, the sampler " +
                      std::to_string(effective_replicates(options.sampler, options.replicates)));
}

RenderStats render_stats(const Scene& scene, const RayCounts& rays_before, uint64_t camera_rays,
                         uint64_t nonfinite, double seconds, const Film& film) {
  RenderStats stats;
  stats.seconds = seconds;
  const RayCounts rays_after = scene.ray_counts();
  const uint64_t closest = rays_after.closest - rays_before.closest;
  stats.camera_samples = camera_rays;
  stats.camera_rays = camera_rays;
  stats.shadow_rays = rays_after.occluded - rays_before.occluded;
  stats.bsdf_rays = closest > camera_rays ? closest - camera_rays : 0;
  stats.nonfinite_samples = nonfinite;
  stats.mean_relative_stderr = film.mean_relative_error();
  return stats;
}

}  // namespace

RenderResult render_film(const Scene& scene, const RenderOptions& options, Film film, const RenderControl& control) {
  check_film(scene, options, film);
  const std::unique_ptr<Integrator> integrator = make_integrator(scene, options);
  const std::unique_ptr<Sampler> prototype =
      make_sampler(options.sampler, options.spp, options.seed, options.replicates);
  const int workers = std::max(1, options.threads > 0 ? std::min(options.threads, tbb::this_task_arena::max_concurrency())
                                                     : tbb::this_task_arena::max_concurrency());
  std::unique_ptr<tbb::global_control> limit;
  if (options.threads > 0)
    limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, options.threads);
  const RayCounts rays_before = scene.ray_counts();
  StopPolicy stop(control);
  ProgressReport progress(film, options, control, stop);
  // One tile renderer per worker thread, for the whole render (with an
  // executor: per slot of its local threads).
  tbb::enumerable_thread_specific<std::unique_ptr<TileRenderer>> renderers;
  std::vector<std::unique_ptr<TileRenderer>> slots(control.executor ? size_t(control.executor->local_threads()) : 0);
  std::atomic<uint64_t> drawn_elsewhere{0};
  const LocalTiles local{[&](int slot, const TileRect& tile) {
                           std::unique_ptr<TileRenderer>& renderer = slots.at(size_t(slot));
                           if (!renderer) renderer = std::make_unique<TileRenderer>(scene, *integrator, *prototype, film);
                           const uint64_t drawn = renderer->render(film, tile, stop);
                           progress.add(drawn);
                           return drawn;
                         },
                         [&](uint64_t samples) {
                           drawn_elsewhere.fetch_add(samples);
                           progress.add(samples);
                         }};

  RenderEnd end = RenderEnd::Complete;
  // After a pass that nothing paused no pixel is pending, and the sweep of
  // the film that would say so is skipped.
  bool pass_done = false;
  for (;;) {
    if ((pass_done || !pass_pending(film)) && !plan_next_pass(film, options, control)) break;
    progress.begin_pass(film);
    const PassTiles pass = pass_tiles(film, control.executor ? control.executor->total_threads() : workers);
    // (Without a time limit the answer is not needed: no sweep of the film.)
    stop.begin_pass(control.time_limit_seconds > 0.0 && film.min_samples() > 0);
    if (control.executor) {
      control.executor->run_pass(film, pass, stop, local);
    } else {
      tbb::parallel_for(tbb::blocked_range<size_t>(0, pass.tiles.size(), 1), [&](const tbb::blocked_range<size_t>& range) {
        std::unique_ptr<TileRenderer>& renderer = renderers.local();
        if (!renderer) renderer = std::make_unique<TileRenderer>(scene, *integrator, *prototype, film);
        for (size_t k = range.begin(); k != range.end(); ++k) progress.add(renderer->render(film, pass.rect(k), stop));
      });
    }
    const Pause why = stop.pause();
    pass_done = why == Pause::None;
    if (why == Pause::Interrupt || why == Pause::TimeLimit) {
      end = why == Pause::Interrupt ? RenderEnd::Interrupted : RenderEnd::TimeLimit;
      break;
    }
    if (why == Pause::Checkpoint) {
      // No checkpoint of a finished film: the final image follows.
      if (!pass_pending(film) && !plan_next_pass(film, options, control)) break;
      if (control.checkpoint) control.checkpoint(film);
      stop.checkpoint_written();
    }
  }
  uint64_t nonfinite = 0;
  for (const std::unique_ptr<TileRenderer>& r : renderers)
    if (r) nonfinite += r->nonfinite();
  for (const std::unique_ptr<TileRenderer>& r : slots)
    if (r) nonfinite += r->nonfinite();
  // This process's rays (the executor adds the others'), every sample drawn.
  RenderStats stats =
      render_stats(scene, rays_before, progress.drawn() - drawn_elsewhere.load(), nonfinite, stop.elapsed(), film);
  stats.camera_samples = stats.camera_rays = progress.drawn();
  return RenderResult{std::move(film), end, stats};
}

std::map<std::string, std::string> render_metadata(const Scene& scene, const RenderOptions& options,
                                                   const Film& film, RenderEnd end, const RenderStats& stats) {
  const Film::SampleRange range = film.sample_range();  // one sweep of the film for the three counts
  std::map<std::string, std::string> m = {
      {"version", RADIANT_VERSION},
      {"scene", scene.source},
      {"spp", std::to_string(options.spp)},
      {"estimator", to_string(options.estimator)},
      {"sampler", to_string(options.sampler)},
      {"replicates", std::to_string(film.replicates())},
      {"seed", std::to_string(options.seed)},
      {"shading", to_string(options.shading)},
      {"shadows", options.shadows ? "on" : "off"},
      {"light_selection", to_string(options.light_selection)},
      {"light_samples", std::to_string(options.light_samples)},
      {"bsdf_samples", std::to_string(options.bsdf_samples)},
      {"cv_samples", adaptive_cv_samples(scene, options) ? "adaptive" : "fixed"},  // auto resolved
      {"render_time_seconds", format_double(stats.seconds)},
      {"mean_relative_stderr", format_double(stats.mean_relative_stderr)},
      {"nonfinite_samples", std::to_string(stats.nonfinite_samples)},
      {"rays_traced", std::to_string(stats.rays())},
      {"rays_per_second", format_double(stats.seconds > 0.0 ? double(stats.rays()) / stats.seconds : 0.0)},
      {"samples_min", std::to_string(range.min)},
      {"samples_max", std::to_string(range.max)},
      {"samples_total", std::to_string(range.total)},
      {"render_end", to_string(end)},
      {"embree_kernels", scene.ray_kernels()},
  };
  if (options.estimator == Estimator::Analytic) m["analytic"] = "unshadowed closed form";
  if (options.shading == ShadingMode::Reference) {
    m["light_estimators"] = light_estimators(scene, options);
  } else {
    const std::string stand_ins = stand_in_summary(scene);
    m["stand_ins"] = stand_ins.empty() ? "none" : stand_ins;
  }
  return m;
}

std::vector<std::string> render_warnings(const Scene& scene, const RenderOptions& options) {
  std::vector<std::string> warnings;
  if (!scene.ray_kernels_pinned())
    warnings.push_back(std::string("Embree traces with ") + scene.ray_kernels() +
                       " kernels: the pixels differ in their last bits from those of a CPU with AVX2 "
                       "(header: embree_kernels)");
  const bool classic = options.shading != ShadingMode::Reference;
  if (scene.lights.empty()) {
    const bool ambient = classic && scene.ambient.mode == AmbientMode::Constant && !is_black(scene.ambient.value);
    warnings.push_back(scene.source + ": the scene has no light: " +
                       (ambient ? "only the ambient term lights it" : "the render is black"));
    return warnings;
  }
  const std::string stand_ins = classic ? stand_in_summary(scene) : std::string();
  if (!stand_ins.empty())
    warnings.push_back(scene.source + ": --shading " + to_string(options.shading) +
                       ": the local models stand in for extended lights with " + stand_ins +
                       " (docs/shading_modes.md; header: stand_ins)");
  return warnings;
}

Image render(const Scene& scene, const RenderOptions& options, const std::vector<std::string>& aovs,
             RenderStats* stats, const std::function<void(double)>& progress) {
  RenderControl control;
  if (progress) control.progress = [&progress](double f, uint64_t) { progress(f); };
  const RenderResult result =
      render_film(scene, options,
                  Film(scene.camera.width(), scene.camera.height(), aovs,
                       effective_replicates(options.sampler, options.replicates)),
                  control);
  Image image = result.film.to_image(false);
  image.metadata = render_metadata(scene, options, result.film, result.end, result.stats);
  if (stats) *stats = result.stats;
  return image;
}

}  // namespace radiant
