// The noise each estimator leaves at equal samples per pixel on one scene
// with a quad light and occlusion (scenes/bench/quad_occlusion.json, 80 x 80,
// 64 spp, one thread, independent sampler so the per-pixel standard error is
// valid):
// the header's mean relative standard error (RenderStats), the render time
// and the efficiency 1 / (relative error^2 x time), printed as one table.
// The sobol row shows the default sampler with mis (its per-pixel standard
// error is computed as if the samples were independent, so it overstates
// the true error of a stratified estimate).
//   radiant_bench --benchmark_filter=EstimatorError
#include <radiant/render.h>
#include <radiant/sampler.h>
#include <radiant/scene_file.h>
#include <radiant/scene_loader.h>

#include <benchmark/benchmark.h>

#include <cstdio>
#include <string>

namespace radiant {
namespace {

constexpr int kSpp = 64;

struct Row {
  Estimator estimator;
  SamplerType sampler;
};

void BM_EstimatorError(benchmark::State& state) {
  const Scene scene = load_scene(std::string(RADIANT_SOURCE_DIR) + "/scenes/bench/quad_occlusion.json");
  const Row rows[] = {{Estimator::Uniform, SamplerType::Independent},   {Estimator::Cosine, SamplerType::Independent},
                      {Estimator::Bsdf, SamplerType::Independent},      {Estimator::Light, SamplerType::Independent},
                      {Estimator::LightArea, SamplerType::Independent}, {Estimator::Mis, SamplerType::Independent},
                      {Estimator::Mis, SamplerType::Sobol}};
  for (auto _ : state) {
    std::printf("\n  %d spp, %dx%d: mean relative standard error per estimator\n", kSpp, scene.camera.width(),
                scene.camera.height());
    std::printf("  %-10s %-12s %10s %9s %12s\n", "estimator", "sampler", "rel.stderr", "time s", "efficiency");
    for (const Row& r : rows) {
      RenderOptions o;
      o.estimator = r.estimator;
      o.sampler = r.sampler;
      o.spp = kSpp;
      o.seed = 1;
      o.threads = 1;
      o.quiet = true;
      RenderStats stats;
      render(scene, o, {}, &stats);
      const double err = stats.mean_relative_stderr;
      const double eff = 1.0 / (err * err * stats.seconds);
      const std::string key = to_string(r.estimator) + (r.sampler == SamplerType::Sobol ? "_sobol" : "");
      state.counters[key + "_rel_stderr"] = err;
      std::printf("  %-10s %-12s %10.4f %9.3f %12.4g\n", to_string(r.estimator).c_str(),
                  to_string(r.sampler).c_str(), err, stats.seconds, eff);
    }
  }
}
BENCHMARK(BM_EstimatorError)->Iterations(1)->Unit(benchmark::kMillisecond);

// The cost of one 2D request (start_pixel_sample + get_2d) per sampler.
void BM_Sampler2D(benchmark::State& state) {
  const auto type = static_cast<SamplerType>(state.range(0));
  auto sampler = make_sampler(type, 64, 1);
  uint32_t i = 0;
  float sum = 0.0f;
  for (auto _ : state) {
    sampler->start_pixel_sample(Pixel(int(i >> 6) & 255, 3), i & 63u, 2);
    const Vec2 u = sampler->get_2d();
    sum += u.x + u.y;
    ++i;
  }
  benchmark::DoNotOptimize(sum);
  state.SetLabel(to_string(type));
  state.SetItemsProcessed(int64_t(state.iterations()));
}
BENCHMARK(BM_Sampler2D)
    ->Arg(int(SamplerType::Independent))
    ->Arg(int(SamplerType::Stratified))
    ->Arg(int(SamplerType::Sobol));

}  // namespace
}  // namespace radiant
