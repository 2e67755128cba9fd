#include <radiant/error.h>
#include <radiant/render.h>

#include "integrators/classic.h"

#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <chrono>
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

// Tiles are 16x16 pixels; a pass with few pending tiles (late adaptive
// passes) is cut into smaller ones, down to 4x4, so that every thread has
// work. The tile size never changes a pixel's samples, only how rays are
// batched.
constexpr int kTileSize = 16, kSmallestTile = 4;
using Clock = std::chrono::steady_clock;

// A round of a tile traces about this many samples at once.
constexpr size_t kRoundSamples = size_t(kTileSize) * kTileSize;

struct PixelSample {
  Pixel pixel;
  uint32_t index;  // the sample's number in its pixel
};

std::string format_double(double v) {
  std::ostringstream os;
  os.precision(9);
  os << v;
  return os.str();
}

// Sets every pixel's pass_target for the next pass; false when the render is
// complete. Without adaptive sampling the passes bring every pixel to 1, 2,
// 4, ... 64 samples, then by 64 a pass up to 256 and by a quarter beyond
// (a step of max(64, n / 4)), so that the
// image is even wherever a time limit, a signal or a checkpoint finds it.
// Adaptive sampling: see RenderControl::target_error.
bool plan_next_pass(Film& film, const RenderOptions& options, const RenderControl& control) {
  const uint32_t cap = static_cast<uint32_t>(options.spp);
  const size_t count = film.pixel_count();
  if (control.target_error > 0.0) {
    // Adaptive targets are whole rounds of the replicates (R samples, one
    // per replicate), so that every stopping decision sees balanced ones.
    const uint32_t R = static_cast<uint32_t>(film.replicates());
    const auto round = [cap, R](uint64_t n) {
      return static_cast<uint32_t>(std::min<uint64_t>(cap, (n + R - 1) / R * R));
    };
    const uint32_t first = round(static_cast<uint32_t>(std::max(1, control.min_spp)));
    bool any = false;
    if (film.min_samples() < first) {
      for (size_t i = 0; i < count; ++i) {
        PixelState& p = film.pixel(i);
        p.pass_target = std::max(p.radiance.n, first);
      }
      return true;
    }
    if (film.mean_relative_error() <= control.target_error) return false;
    for (size_t i = 0; i < count; ++i) {
      PixelState& p = film.pixel(i);
      const uint32_t n = p.radiance.n;
      p.pass_target = n;
      // A pixel whose error is unknown (fewer than 2 samples) is never done.
      if (n >= cap || film.relative_error(i) <= control.target_error) continue;
      const uint32_t more = std::max({first, n / 4, 1u});
      p.pass_target = std::max(n + 1, round(uint64_t(n) + more));
      any = true;
    }
    return any;
  }
  const uint32_t reached = film.max_samples();
  const uint32_t step = std::max(1u, std::min(reached, std::max(64u, reached / 4)));
  // Pixels a stopped pass left behind first catch up with the others.
  const uint64_t next = film.min_samples() < reached ? uint64_t(reached) : uint64_t(reached) + step;
  const uint32_t level = static_cast<uint32_t>(std::min<uint64_t>(cap, next));
  bool any = false;
  for (size_t i = 0; i < count; ++i) {
    PixelState& p = film.pixel(i);
    p.pass_target = std::max(p.radiance.n, level);
    any = any || p.radiance.n < p.pass_target;
  }
  return any;
}

bool pass_pending(const Film& film) {
  for (size_t i = 0; i < film.pixel_count(); ++i)
    if (film.pixel(i).radiance.n < film.pixel(i).pass_target) return true;
  return false;
}

// Why the tiles stopped early: the first reason seen wins.
enum class Pause { None = 0, Checkpoint, TimeLimit, Interrupt };

}  // namespace

RenderResult render_film(const Scene& scene, const RenderOptions& options, Film film, const RenderControl& control) {
  const int width = film.width(), height = film.height();
  if (width != scene.camera.width() || height != scene.camera.height())
    throw RenderError("render: the film is " + std::to_string(width) + "x" + std::to_string(height) +
                      ", the camera " + std::to_string(scene.camera.width()) + "x" +
                      std::to_string(scene.camera.height()));
  const bool aov_albedo = film.has_aov("albedo"), aov_normal = film.has_aov("normal"),
             aov_depth = film.has_aov("depth");

  const std::unique_ptr<Integrator> integrator = make_integrator(scene, options);
  if (film.replicates() != effective_replicates(options.sampler, options.replicates))
    throw RenderError("render: the film has " + std::to_string(film.replicates()) + " replicates, the sampler " +
                      std::to_string(effective_replicates(options.sampler, options.replicates)));
  const std::unique_ptr<Sampler> prototype =
      make_sampler(options.sampler, options.spp, options.seed, options.replicates);

  const int workers = std::max(1, options.threads > 0 ? std::min(options.threads, tbb::this_task_arena::max_concurrency())
                                                     : tbb::this_task_arena::max_concurrency());
  std::atomic<uint64_t> nonfinite{0}, samples_drawn{0};
  std::mutex progress_mutex;

  std::unique_ptr<tbb::global_control> limit;
  if (options.threads > 0) {
    limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, options.threads);
  }
  const RayCounts rays_before = scene.ray_counts();
  const auto start = Clock::now();
  const auto elapsed = [&start] { return std::chrono::duration<double>(Clock::now() - start).count(); };
  double next_checkpoint = control.checkpoint_seconds > 0.0 ? control.checkpoint_seconds : -1.0;
  const uint64_t planned_samples = uint64_t(width) * height * uint64_t(options.spp);
  const uint64_t samples_at_start = film.total_samples();
  double error_progress = 0.0;  // adaptive: (target / error)^2, the share of the samples still to come

  RenderEnd end = RenderEnd::Complete;
  for (;;) {
    if (!pass_pending(film) && !plan_next_pass(film, options, control)) break;
    if (control.target_error > 0.0) {
      const double e = film.mean_relative_error();
      error_progress = e > 0.0 ? std::min(1.0, std::pow(control.target_error / e, 2.0)) : 0.0;
    }
    // The pass's tiles: those with a pending pixel.
    std::vector<int> tiles;
    int tile_size = kTileSize, tiles_x = 0;
    for (;;) {
      tiles.clear();
      tiles_x = (width + tile_size - 1) / tile_size;
      const int tiles_y = (height + tile_size - 1) / tile_size;
      for (int t = 0; t < tiles_x * tiles_y; ++t) {
        const int x0 = (t % tiles_x) * tile_size, y0 = (t / tiles_x) * tile_size;
        bool pending = false;
        for (int y = y0; y < std::min(y0 + tile_size, height) && !pending; ++y)
          for (int x = x0; x < std::min(x0 + tile_size, width) && !pending; ++x)
            pending = film.pixel(x, y).radiance.n < film.pixel(x, y).pass_target;
        if (pending) tiles.push_back(t);
      }
      if (tile_size == kSmallestTile || tiles.size() >= size_t(4 * workers)) break;
      tile_size /= 2;
    }
    std::atomic<int> pause{int(Pause::None)};
    std::atomic<bool> progressed{false};
    // The clock stops a render only once every pixel has a sample.
    const bool may_time_out = control.time_limit_seconds > 0.0 && film.min_samples() > 0;
    // Checked before every round of a tile: one clock read per round, a
    // few hundred pixel samples apart.
    const auto should_stop = [&]() -> bool {
      if (pause.load(std::memory_order_relaxed) != int(Pause::None)) return true;
      Pause why = Pause::None;
      if (control.interrupt && control.interrupt->load(std::memory_order_relaxed)) {
        why = Pause::Interrupt;
      } else if (may_time_out || next_checkpoint > 0.0) {
        const double t = elapsed();
        if (may_time_out && t >= control.time_limit_seconds)
          why = Pause::TimeLimit;
        else if (next_checkpoint > 0.0 && t >= next_checkpoint && progressed.load(std::memory_order_relaxed))
          why = Pause::Checkpoint;  // only once this round has drawn samples, so that rounds always progress
      }
      if (why == Pause::None) return false;
      int expected = int(Pause::None);
      pause.compare_exchange_strong(expected, int(why));
      return true;
    };

    tbb::parallel_for(tbb::blocked_range<size_t>(0, tiles.size(), 1), [&](const tbb::blocked_range<size_t>& range) {
      std::unique_ptr<Sampler> sampler = prototype->clone();
      std::vector<Ray> rays;
      std::vector<std::optional<SurfaceHit>> hits;
      std::vector<PixelSample> active;  // the samples of this round
      std::vector<Rgb> values;    // this round's sample of each active pixel
      std::vector<uint8_t> blocked;
      DeferredShadows deferred;
      for (size_t k = range.begin(); k != range.end(); ++k) {
        const int tile = tiles[k];
        const int x0 = (tile % tiles_x) * tile_size, y0 = (tile / tiles_x) * tile_size;
        const int x1 = std::min(x0 + tile_size, width), y1 = std::min(y0 + tile_size, height);
        uint64_t drawn = 0;
        for (;;) {
          if (should_stop()) break;
          // This round's samples: one per pending pixel, or several in a
          // row when few pixels are pending (late adaptive passes), so that
          // a round traces about a full tile of rays. Each pixel draws
          // sample numbers n, n + 1, ... from its count n.
          size_t pending = 0;
          for (int y = y0; y < y1; ++y)
            for (int x = x0; x < x1; ++x) pending += film.pixel(x, y).radiance.n < film.pixel(x, y).pass_target;
          if (pending == 0) break;
          const uint32_t per_pixel = static_cast<uint32_t>(std::max<size_t>(1, kRoundSamples / pending));
          active.clear();
          for (int y = y0; y < y1; ++y)
            for (int x = x0; x < x1; ++x) {
              const PixelState& p = film.pixel(x, y);
              const uint32_t take = p.radiance.n < p.pass_target ? std::min(per_pixel, p.pass_target - p.radiance.n) : 0;
              for (uint32_t j = 0; j < take; ++j) active.push_back({Pixel(x, y), p.radiance.n + j});
            }
          // Camera rays for the round, traced together.
          rays.resize(active.size());
          hits.resize(active.size());
          for (size_t i = 0; i < active.size(); ++i) {
            const Pixel px = active[i].pixel;
            sampler->start_pixel_sample(px, active[i].index);
            const Vec2 jitter = sampler->get_2d();
            rays[i] = scene.camera.generate_ray(Vec2(float(px.x), float(px.y)) + jitter);
          }
          scene.intersect(rays, hits);
          // Shading, resuming each pixel's sample after its two camera
          // dimensions; shadow rays that only need an occlusion test are
          // collected for the whole tile.
          values.resize(active.size());
          deferred.clear();
          for (size_t i = 0; i < active.size(); ++i) {
            sampler->start_pixel_sample(active[i].pixel, active[i].index, 2);
            deferred.current = static_cast<uint32_t>(i);
            values[i] = integrator->li_deferred(rays[i], hits[i], *sampler, deferred);
          }
          // The tile's shadow rays, coherent (one light, neighbouring
          // pixels), as 16-wide packets; unblocked ones add their light.
          blocked.resize(deferred.rays.size());
          scene.occluded(deferred.rays, blocked);
          for (size_t j = 0; j < deferred.rays.size(); ++j) {
            if (!blocked[j]) values[deferred.samples[j]] += deferred.contributions[j];
          }
          // The samples into the pixels' statistics, each pixel's in the
          // order of their numbers; a non-finite sample is counted and
          // replaced by 0, never written.
          for (size_t i = 0; i < active.size(); ++i) {
            const size_t index = size_t(active[i].pixel.y) * width + active[i].pixel.x;
            PixelState& p = film.pixel(index);
            Rgb L = values[i];
            if (!is_finite(L)) {
              nonfinite.fetch_add(1, std::memory_order_relaxed);
              L = Rgb(0.0f);
            }
            film.add_sample(index, L);
            if (hits[i]) {
              if (aov_albedo && hits[i]->bsdf) p.albedo += Vec3d(hits[i]->bsdf->diffuse_albedo());
              if (aov_normal) p.normal += Vec3d(hits[i]->ns);
              if (aov_depth) p.depth += hits[i]->t;
            }
          }
          drawn += active.size();
          progressed.store(true, std::memory_order_relaxed);
        }
        const uint64_t done = samples_drawn.fetch_add(drawn) + drawn;
        if (control.progress) {
          double fraction = planned_samples ? double(samples_at_start + done) / double(planned_samples) : 1.0;
          if (control.time_limit_seconds > 0.0) fraction = std::max(fraction, elapsed() / control.time_limit_seconds);
          fraction = std::min(1.0, std::max(fraction, error_progress));
          std::lock_guard lock(progress_mutex);
          control.progress(fraction, done);
        }
      }
    });

    const Pause why = Pause(pause.load());
    if (why == Pause::Interrupt) {
      end = RenderEnd::Interrupted;
      break;
    }
    if (why == Pause::TimeLimit) {
      end = RenderEnd::TimeLimit;
      break;
    }
    if (why == Pause::Checkpoint) {
      // No checkpoint of a finished film: the final image follows.
      if (!pass_pending(film) && !plan_next_pass(film, options, control)) break;
      if (control.checkpoint) control.checkpoint(film);
      next_checkpoint = elapsed() + control.checkpoint_seconds;
    }
  }

  RenderResult result{std::move(film), end, {}};
  RenderStats& stats = result.stats;
  stats.seconds = elapsed();
  const RayCounts rays_after = scene.ray_counts();
  const uint64_t camera_rays = samples_drawn.load();
  const uint64_t closest = rays_after.closest - rays_before.closest;
  stats.camera_samples = camera_rays;
  stats.camera_rays = camera_rays;
  stats.shadow_rays = rays_after.occluded - rays_before.occluded;
  stats.bsdf_rays = closest > camera_rays ? closest - camera_rays : 0;
  stats.nonfinite_samples = nonfinite.load();
  stats.mean_relative_stderr = result.film.mean_relative_error();
  return result;
}

std::map<std::string, std::string> render_metadata(const Scene& scene, const RenderOptions& options,
                                                   const Film& film, RenderEnd end, const RenderStats& stats) {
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
      {"render_time_seconds", format_double(stats.seconds)},
      {"mean_relative_stderr", format_double(stats.mean_relative_stderr)},
      {"nonfinite_samples", std::to_string(stats.nonfinite_samples)},
      {"rays_traced", std::to_string(stats.rays())},
      {"rays_per_second", format_double(stats.seconds > 0.0 ? double(stats.rays()) / stats.seconds : 0.0)},
      {"samples_min", std::to_string(film.min_samples())},
      {"samples_max", std::to_string(film.max_samples())},
      {"samples_total", std::to_string(film.total_samples())},
      {"render_end", to_string(end)},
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
  const bool classic = options.shading != ShadingMode::Reference;
  if (scene.lights.empty()) {
    const bool ambient = classic && scene.ambient.mode == AmbientMode::Constant && !is_black(scene.ambient.value);
    return {scene.source + ": the scene has no light: " +
            (ambient ? "only the ambient term lights it" : "the render is black")};
  }
  if (!classic) return {};
  const std::string stand_ins = stand_in_summary(scene);
  if (stand_ins.empty()) return {};
  return {scene.source + ": --shading " + to_string(options.shading) +
          ": the local models stand in for extended lights with " + stand_ins +
          " (docs/shading_modes.md; header: stand_ins)"};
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
