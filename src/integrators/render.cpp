#include <radiant/error.h>
#include <radiant/render.h>

#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <sstream>

namespace radiant {

std::vector<std::string> parse_aov_list(const std::string& list) {
  std::vector<std::string> out;
  std::stringstream ss(list);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item.empty()) continue;
    if (item != "albedo" && item != "normal" && item != "depth" && item != "stderr") {
      throw InputError("--aov: unknown AOV '" + item + "' (expected albedo, normal, depth, stderr)");
    }
    if (std::find(out.begin(), out.end(), item) == out.end()) out.push_back(item);
  }
  return out;
}

namespace {

constexpr int kTileSize = 16;

struct AovAccumulator {
  Vec3d albedo{0.0}, normal{0.0};
  double depth = 0.0;
};

std::string format_double(double v) {
  std::ostringstream os;
  os.precision(9);
  os << v;
  return os.str();
}

}  // namespace

Image render(const Scene& scene, const RenderOptions& options, const std::vector<std::string>& aovs,
             RenderStats* stats, const std::function<void(double)>& progress) {
  const int width = scene.camera.width(), height = scene.camera.height();
  const auto has_aov = [&](const char* name) { return std::find(aovs.begin(), aovs.end(), name) != aovs.end(); };
  const bool aov_albedo = has_aov("albedo"), aov_normal = has_aov("normal"), aov_depth = has_aov("depth"),
             aov_stderr = has_aov("stderr");

  std::vector<std::string> names = {"R", "G", "B"};
  if (aov_albedo) names.insert(names.end(), {"albedo.R", "albedo.G", "albedo.B"});
  if (aov_normal) names.insert(names.end(), {"normal.X", "normal.Y", "normal.Z"});
  if (aov_depth) names.push_back("depth.Z");
  if (aov_stderr) names.insert(names.end(), {"stderr.R", "stderr.G", "stderr.B"});
  Image image(width, height, names);
  const int c_albedo = image.channel("albedo.R"), c_normal = image.channel("normal.X"),
            c_depth = image.channel("depth.Z"), c_stderr = image.channel("stderr.R");

  const std::unique_ptr<Integrator> integrator = make_integrator(scene, options);
  const std::unique_ptr<Sampler> prototype = make_sampler(options.sampler, options.spp, options.seed);

  const int tiles_x = (width + kTileSize - 1) / kTileSize, tiles_y = (height + kTileSize - 1) / kTileSize;
  const int tile_count = tiles_x * tiles_y;
  std::atomic<int> tiles_done{0};
  std::atomic<uint64_t> nonfinite{0};
  std::vector<double> rel_err(size_t(width) * height, -1.0);
  std::mutex progress_mutex;

  std::unique_ptr<tbb::global_control> limit;
  if (options.threads > 0) {
    limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, options.threads);
  }
  const RayCounts rays_before = scene.accel().ray_counts();
  const auto start = std::chrono::steady_clock::now();

  tbb::parallel_for(tbb::blocked_range<int>(0, tile_count, 1), [&](const tbb::blocked_range<int>& range) {
    std::unique_ptr<Sampler> sampler = prototype->clone();
    std::vector<Ray> rays;
    std::vector<std::optional<SurfaceHit>> hits;
    std::vector<PixelStats> pixel_stats;
    std::vector<AovAccumulator> pixel_aovs;
    std::vector<Rgb> values;  // this pass's sample of each pixel
    std::vector<uint8_t> blocked;
    DeferredShadows deferred;
    for (int tile = range.begin(); tile != range.end(); ++tile) {
      const int x0 = (tile % tiles_x) * kTileSize, y0 = (tile / tiles_x) * kTileSize;
      const int x1 = std::min(x0 + kTileSize, width), y1 = std::min(y0 + kTileSize, height);
      const int tw = x1 - x0, th = y1 - y0;
      rays.resize(size_t(tw) * th);
      hits.resize(rays.size());
      pixel_stats.assign(rays.size(), PixelStats{});
      pixel_aovs.assign(rays.size(), AovAccumulator{});
      for (int s = 0; s < options.spp; ++s) {
        // Camera rays for the whole tile, traced together.
        for (int y = y0; y < y1; ++y) {
          for (int x = x0; x < x1; ++x) {
            sampler->start_pixel_sample(Pixel(x, y), static_cast<uint32_t>(s));
            const Vec2 jitter = sampler->get_2d();
            rays[size_t(y - y0) * tw + (x - x0)] = scene.camera.generate_ray(Vec2(float(x), float(y)) + jitter);
          }
        }
        scene.intersect(rays, hits);
        // Shading, resuming each pixel's sample after its two camera
        // dimensions; shadow rays that only need an occlusion test are
        // collected for the whole tile.
        values.resize(rays.size());
        deferred.clear();
        for (int y = y0; y < y1; ++y) {
          for (int x = x0; x < x1; ++x) {
            const size_t i = size_t(y - y0) * tw + (x - x0);
            sampler->start_pixel_sample(Pixel(x, y), static_cast<uint32_t>(s), 2);
            deferred.current = static_cast<uint32_t>(i);
            values[i] = integrator->li_deferred(rays[i], hits[i], *sampler, deferred);
          }
        }
        // The tile's shadow rays, coherent (one light, neighbouring pixels),
        // as 16-wide packets; unblocked ones add their light.
        blocked.resize(deferred.rays.size());
        scene.accel().occluded(deferred.rays, blocked, TraceMode::Packet16);
        for (size_t k = 0; k < deferred.rays.size(); ++k) {
          if (!blocked[k]) values[deferred.samples[k]] += deferred.contributions[k];
        }
        // The samples into the pixels' statistics.
        for (int y = y0; y < y1; ++y) {
          for (int x = x0; x < x1; ++x) {
            const size_t i = size_t(y - y0) * tw + (x - x0);
            Rgb L = values[i];
            if (!is_finite(L)) {
              nonfinite.fetch_add(1, std::memory_order_relaxed);
              L = Rgb(0.0f);
            }
            pixel_stats[i].add(L);
            if (hits[i]) {
              AovAccumulator& a = pixel_aovs[i];
              if (hits[i]->bsdf) a.albedo += Vec3d(hits[i]->bsdf->diffuse_albedo());
              a.normal += Vec3d(hits[i]->ns);
              a.depth += hits[i]->t;
            }
          }
        }
      }
      // Write the tile.
      for (int y = y0; y < y1; ++y) {
        for (int x = x0; x < x1; ++x) {
          const size_t i = size_t(y - y0) * tw + (x - x0);
          const PixelStats& ps = pixel_stats[i];
          for (int c = 0; c < 3; ++c) image.at(c, x, y) = static_cast<float>(ps.mean[c]);
          const Vec3d se = ps.standard_error();
          if (c_stderr >= 0)
            for (int c = 0; c < 3; ++c) image.at(c_stderr + c, x, y) = static_cast<float>(se[c]);
          const double mean_lum = luminance(Rgb(ps.mean));
          if (mean_lum > 1e-6) rel_err[size_t(y) * width + x] = luminance(Rgb(se)) / mean_lum;
          const double inv = 1.0 / options.spp;
          const AovAccumulator& a = pixel_aovs[i];
          if (c_albedo >= 0)
            for (int c = 0; c < 3; ++c) image.at(c_albedo + c, x, y) = static_cast<float>(a.albedo[c] * inv);
          if (c_normal >= 0)
            for (int c = 0; c < 3; ++c) image.at(c_normal + c, x, y) = static_cast<float>(a.normal[c] * inv);
          if (c_depth >= 0) image.at(c_depth, x, y) = static_cast<float>(a.depth * inv);
        }
      }
      const int done = ++tiles_done;
      if (progress) {
        std::lock_guard lock(progress_mutex);
        progress(double(done) / tile_count);
      }
    }
  });

  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const RayCounts rays_after = scene.accel().ray_counts();
  const uint64_t camera_rays = uint64_t(width) * height * options.spp;
  const uint64_t closest = rays_after.closest - rays_before.closest;
  const uint64_t shadow_rays = rays_after.occluded - rays_before.occluded;
  const uint64_t bsdf_rays = closest > camera_rays ? closest - camera_rays : 0;
  const uint64_t rays_traced = closest + shadow_rays;
  double rel_sum = 0.0;
  size_t rel_n = 0;
  for (double r : rel_err)
    if (r >= 0.0) {
      rel_sum += r;
      ++rel_n;
    }
  const double mean_rel = rel_n ? rel_sum / rel_n : 0.0;

  image.metadata = {
      {"version", RADIANT_VERSION},
      {"scene", scene.source},
      {"spp", std::to_string(options.spp)},
      {"estimator", to_string(options.estimator)},
      {"sampler", to_string(options.sampler)},
      {"seed", std::to_string(options.seed)},
      {"shading", to_string(options.shading)},
      {"shadows", options.shadows ? "on" : "off"},
      {"light_selection", to_string(options.light_selection)},
      {"light_samples", std::to_string(options.light_samples)},
      {"bsdf_samples", std::to_string(options.bsdf_samples)},
      {"render_time_seconds", format_double(seconds)},
      {"mean_relative_stderr", format_double(mean_rel)},
      {"nonfinite_samples", std::to_string(nonfinite.load())},
      {"rays_traced", std::to_string(rays_traced)},
      {"rays_per_second", format_double(seconds > 0.0 ? double(rays_traced) / seconds : 0.0)},
  };
  if (options.estimator == Estimator::Analytic) image.metadata["analytic"] = "unshadowed closed form";
  if (stats) {
    stats->seconds = seconds;
    stats->mean_relative_stderr = mean_rel;
    stats->camera_samples = camera_rays;
    stats->camera_rays = camera_rays;
    stats->shadow_rays = shadow_rays;
    stats->bsdf_rays = bsdf_rays;
  }
  return image;
}

}  // namespace radiant
