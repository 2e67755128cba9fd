// Micro-benchmarks of the samplers of src/samplers/ (independent, stratified,
// sobol), made by make_sampler() at 64 samples per pixel and called through
// the Sampler interface as the renderer does. Pixels and sample indices
// cycle over a 256 x 256 image at 64 spp. The cases, per sampler:
//   start_pixel_sample  one call
//   start+get_1d        start_pixel_sample then one get_1d
//   start+get_2d        start_pixel_sample then one get_2d (a camera jitter)
//   get_1d_x16          start_pixel_sample then 16 get_1d; items = the 16
//                       get_1d calls (the start's cost is spread over them)
//   get_2d_x8           start_pixel_sample then 8 get_2d; items = 8 calls
//   mis_pixel_sample    what one pixel sample of a mis render asks for
//                       (src/integrators/render.cpp, direct.cpp with one
//                       light and one BSDF sample): start at dimension 0,
//                       get_2d (camera), start again at dimension 2, then
//                       get_1d + get_2d (light choice and light sample) and
//                       get_1d + get_2d (lobe and direction): 8 dimensions;
//                       items = pixel samples
//   mis_pixel_sample_4x4 the same with 4 light and 4 BSDF samples:
//                       2 + 4 x 3 + 4 x 3 = 26 dimensions; items = pixel samples
// The sequences also report a "dimensions" rate counter (coordinates per
// second). Items = calls (or pixel samples, as said); the label names the
// routine. (bench/micro/estimator_bench.cpp's BM_Sampler2D is the older
// start+get_2d case at dimension 2.)
//
// Run:
//   build/radiant_bench --benchmark_filter='^BM_MicroSampler'
//   build/radiant_bench --benchmark_filter='^BM_Micro' --benchmark_out=micro.json --benchmark_out_format=json
//   /usr/bin/python3 bench/micro/micro_table.py micro.json
#include <radiant/sampler.h>

#include <benchmark/benchmark.h>

#include <string>

namespace radiant {
namespace {

constexpr int kSpp = 64;
constexpr double kMinTime = 0.05;  // seconds per case

enum class Case { Start, Start1D, Start2D, Get1Dx16, Get2Dx8, Mis, Mis4x4 };

struct CaseInfo {
  const char* name;
  int items;       // items per iteration
  int dimensions;  // coordinates drawn per iteration
};

constexpr CaseInfo kCases[] = {
    {"start_pixel_sample", 1, 0}, {"start+get_1d", 1, 1},        {"start+get_2d", 1, 2},
    {"get_1d_x16", 16, 16},       {"get_2d_x8", 8, 16},          {"mis_pixel_sample", 1, 8},
    {"mis_pixel_sample_4x4", 1, 26},
};

// Pixel and sample index of the i-th call: samples of one pixel in a row.
inline Pixel pixel_of(uint32_t i) { return Pixel(int(i >> 6) & 255, int(i >> 14) & 255); }
inline uint32_t index_of(uint32_t i) { return i & uint32_t(kSpp - 1); }

void bench_sampler(benchmark::State& state, SamplerType type, Case c) {
  const auto owned = make_sampler(type, kSpp, 1);
  Sampler& s = *owned;
  uint32_t i = 0;
  switch (c) {
    case Case::Start:
      for (auto _ : state) {
        s.start_pixel_sample(pixel_of(i), index_of(i), 2);
        benchmark::ClobberMemory();
        ++i;
      }
      break;
    case Case::Start1D:
      for (auto _ : state) {
        s.start_pixel_sample(pixel_of(i), index_of(i), 2);
        benchmark::DoNotOptimize(s.get_1d());
        ++i;
      }
      break;
    case Case::Start2D:
      for (auto _ : state) {
        s.start_pixel_sample(pixel_of(i), index_of(i), 0);
        benchmark::DoNotOptimize(s.get_2d());
        ++i;
      }
      break;
    case Case::Get1Dx16:
      for (auto _ : state) {
        s.start_pixel_sample(pixel_of(i), index_of(i), 2);
        for (int k = 0; k < 16; ++k) benchmark::DoNotOptimize(s.get_1d());
        ++i;
      }
      break;
    case Case::Get2Dx8:
      for (auto _ : state) {
        s.start_pixel_sample(pixel_of(i), index_of(i), 2);
        for (int k = 0; k < 8; ++k) benchmark::DoNotOptimize(s.get_2d());
        ++i;
      }
      break;
    case Case::Mis:
    case Case::Mis4x4: {
      const int n = c == Case::Mis ? 1 : 4;
      for (auto _ : state) {
        s.start_pixel_sample(pixel_of(i), index_of(i), 0);
        benchmark::DoNotOptimize(s.get_2d());  // camera
        s.start_pixel_sample(pixel_of(i), index_of(i), 2);
        for (int k = 0; k < n; ++k) {  // light choice, light sample
          benchmark::DoNotOptimize(s.get_1d());
          benchmark::DoNotOptimize(s.get_2d());
        }
        for (int k = 0; k < n; ++k) {  // lobe choice, direction
          benchmark::DoNotOptimize(s.get_1d());
          benchmark::DoNotOptimize(s.get_2d());
        }
        ++i;
      }
      break;
    }
  }
  const CaseInfo& info = kCases[int(c)];
  state.SetItemsProcessed(int64_t(state.iterations()) * info.items);
  if (info.dimensions > 0) {
    state.counters["dimensions"] =
        benchmark::Counter(double(state.iterations()) * info.dimensions, benchmark::Counter::kIsRate);
  }
  state.SetLabel("sampler " + to_string(type) + " " + info.name);
}

const bool kRegistered = [] {
  for (SamplerType type : {SamplerType::Independent, SamplerType::Stratified, SamplerType::Sobol}) {
    for (int c = 0; c < int(std::size(kCases)); ++c) {
      const std::string name = "BM_MicroSampler/" + to_string(type) + "/" + kCases[c].name;
      benchmark::RegisterBenchmark(name.c_str(), bench_sampler, type, Case(c))->MinTime(kMinTime);
    }
  }
  return true;
}();

}  // namespace
}  // namespace radiant
