// Raw Embree ray throughput against the full render, per estimator, on the
// same scene (scenes/bench/quad_occlusion.json: a quad light, a box and a
// sphere over a floor), single thread, 16 spp, best of 5 (rays) and 3
// (renders) timings. One run reports, for each estimator,
// camera samples per second and the ratio of its render time to the time
// Scene::intersect needs for the same camera rays alone ("primary-ray
// equivalents" per camera sample: 1 would mean shading is free).
//   radiant_bench --benchmark_filter=Throughput
#include <radiant/hash.h>
#include <radiant/render.h>
#include <radiant/scene_file.h>
#include <radiant/scene_loader.h>

#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

namespace radiant {
namespace {

constexpr int kSpp = 16;

Scene throughput_scene() { return load_scene(std::string(RADIANT_SOURCE_DIR) + "/scenes/bench/quad_occlusion.json"); }

// Seconds to trace every camera ray of a kSpp render, in tiles of 256 rays.
double trace_camera_rays(const Scene& scene, uint64_t* rays_traced) {
  const int w = scene.camera.width(), h = scene.camera.height();
  std::vector<Ray> rays;
  rays.reserve(size_t(w) * h * kSpp);
  for (int s = 0; s < kSpp; ++s)
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const uint64_t k = hash_values(uint32_t(x), uint32_t(y), uint32_t(s));
        const Vec2 j(bits_to_unit_float(uint32_t(k)), bits_to_unit_float(uint32_t(k >> 32)));
        rays.push_back(scene.camera.generate_ray(Vec2(float(x), float(y)) + j));
      }
  std::vector<std::optional<SurfaceHit>> hits(256);
  const auto start = std::chrono::steady_clock::now();
  size_t hit_count = 0;
  for (size_t i = 0; i < rays.size(); i += 256) {
    const size_t n = std::min<size_t>(256, rays.size() - i);
    scene.intersect(std::span<const Ray>(rays.data() + i, n), std::span<std::optional<SurfaceHit>>(hits.data(), n));
    for (size_t k = 0; k < n; ++k) hit_count += hits[k].has_value();
  }
  benchmark::DoNotOptimize(hit_count);
  *rays_traced = rays.size();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

const Estimator kEstimators[] = {Estimator::Uniform, Estimator::Cosine, Estimator::Bsdf,
                                 Estimator::Light,   Estimator::LightArea, Estimator::Mis};

void BM_ThroughputRatios(benchmark::State& state) {
  const Scene scene = throughput_scene();
  for (auto _ : state) {
    uint64_t rays = 0;
    // The best of five trace timings, the ray count per second.
    double trace = 1e30;
    for (int r = 0; r < 5; ++r) trace = std::min(trace, trace_camera_rays(scene, &rays));
    state.counters["camera_rays_per_s"] = double(rays) / trace;
    std::printf("\n  camera rays alone: %.3g rays/s (%llu rays, %.4f s)\n", rays / trace,
                static_cast<unsigned long long>(rays), trace);
    std::printf("  %-10s %14s %12s\n", "estimator", "samples/s", "time ratio");
    for (Estimator e : kEstimators) {
      RenderOptions o;
      o.estimator = e;
      o.spp = kSpp;
      o.sampler = SamplerType::Sobol;
      o.threads = 1;
      o.quiet = true;
      RenderStats stats;
      double best = 1e30;
      for (int r = 0; r < 3; ++r) {
        render(scene, o, {}, &stats);
        best = std::min(best, stats.seconds);
      }
      const double ratio = best / trace;
      state.counters[to_string(e) + "_ratio"] = ratio;
      std::printf("  %-10s %14.3g %12.2f\n", to_string(e).c_str(), double(stats.camera_samples) / best, ratio);
    }
  }
}
BENCHMARK(BM_ThroughputRatios)->Iterations(1)->Unit(benchmark::kMillisecond);

// Camera rays alone, as a conventional benchmark (items = rays).
void BM_CameraRays(benchmark::State& state) {
  const Scene scene = throughput_scene();
  uint64_t rays = 0;
  for (auto _ : state) {
    const double s = trace_camera_rays(scene, &rays);
    benchmark::DoNotOptimize(s);
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(rays));
}
BENCHMARK(BM_CameraRays)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace radiant
