// Flat, Gouraud and Phong shading of a tessellated sphere against the true
// sphere under the reference (docs/shading_modes.md): the render time of
// each (single thread, 256 x 256, 4 jittered samples per pixel) and, as the
// counter rel_rms, the relative RMS difference of the luminance image from
// the true sphere's reference render with the same camera samples
// (sqrt(mean (L - L_ref)^2) / mean L_ref over all pixels, so the inscribed
// silhouette counts too).
//   radiant_bench --benchmark_filter=Tessellation
#include <radiant/render.h>
#include <radiant/scene_file.h>
#include <radiant/scene_loader.h>

#include <benchmark/benchmark.h>

#include <cmath>
#include <map>
#include <string>

namespace radiant {
namespace {

constexpr int kResolution = 256;
constexpr int kSpp = 4;

// The same glossy sphere as tests/integrators/classic_test.cpp, true or
// tessellated into n_theta x 2 n_theta.
Scene sphere_scene(int n_theta) {
  const std::string tess =
      n_theta > 0 ? R"(, "tessellation": [)" + std::to_string(n_theta) + ", " + std::to_string(2 * n_theta) + "]" : "";
  const std::string text = R"({
    "camera": {"position": [0, 0, 4], "look_at": [0, 0, 0], "fov_y": 35,
               "resolution": [)" + std::to_string(kResolution) + ", " + std::to_string(kResolution) + R"(]},
    "materials": {"glossy": {"type": "phong", "diffuse": [0.6, 0.4, 0.3], "specular": 0.3,
                             "exponent": 20, "variant": "normalized"}},
    "shapes": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "glossy")" + tess + R"(}],
    "lights": [{"type": "point", "position": [2.5, 2, 3], "intensity": 12}]
  })";
  return build_scene(parse_scene_text(text, "tessellation_bench.json", RADIANT_SOURCE_DIR));
}

RenderOptions options_for(ShadingMode mode) {
  RenderOptions o;
  o.shading = mode;
  o.spp = kSpp;
  o.sampler = SamplerType::Independent;
  o.seed = 11;
  o.threads = 1;
  o.quiet = true;
  return o;
}

const Image& reference_image() {
  static const Image image = [] {
    const Scene truth = sphere_scene(0);
    return render(truth, options_for(ShadingMode::Reference), {});
  }();
  return image;
}

double relative_rms(const Image& a, const Image& ref) {
  double se = 0.0, sum = 0.0;
  for (int y = 0; y < ref.height; ++y)
    for (int x = 0; x < ref.width; ++x) {
      const double l = luminance(a.rgb(x, y)), l_ref = luminance(ref.rgb(x, y));
      se += (l - l_ref) * (l - l_ref);
      sum += l_ref;
    }
  const double n = double(ref.width) * ref.height;
  return std::sqrt(se / n) / (sum / n);
}

void BM_Tessellation(benchmark::State& state, ShadingMode mode) {
  const int n_theta = static_cast<int>(state.range(0));
  const Scene scene = sphere_scene(n_theta);
  const RenderOptions options = options_for(mode);
  Image image;
  for (auto _ : state) {
    image = render(scene, options, {});
    benchmark::DoNotOptimize(image.planes[0].data());
  }
  state.counters["rel_rms"] = relative_rms(image, reference_image());
  state.counters["triangles"] = double(scene.surfaces[0].mesh ? scene.surfaces[0].mesh->triangle_count() : 0);
}

void BM_TessellationReference(benchmark::State& state) {
  const Scene scene = sphere_scene(0);
  for (auto _ : state) benchmark::DoNotOptimize(render(scene, options_for(ShadingMode::Reference), {}).planes[0].data());
  state.counters["rel_rms"] = 0.0;
}

void tessellations(benchmark::internal::Benchmark* b) {
  for (const int n : {8, 16, 32, 64, 128, 256}) b->Arg(n);
  b->Unit(benchmark::kMillisecond)->MinTime(0.3);
}

BENCHMARK(BM_TessellationReference)->Unit(benchmark::kMillisecond)->MinTime(0.3);
BENCHMARK_CAPTURE(BM_Tessellation, flat, ShadingMode::Flat)->Apply(tessellations);
BENCHMARK_CAPTURE(BM_Tessellation, gouraud, ShadingMode::Gouraud)->Apply(tessellations);
BENCHMARK_CAPTURE(BM_Tessellation, phong, ShadingMode::Phong)->Apply(tessellations);

}  // namespace
}  // namespace radiant
