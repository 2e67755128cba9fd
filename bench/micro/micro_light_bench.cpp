// Micro-benchmarks of every light of src/lights/: sample_li() with each
// LightStrategy the light distinguishes (Best, Area), pdf_li() with each, and
// le(). Delta lights (point, spot, directional) only have sample_li (their
// strategies are the same code, pdf_li is 0 and le the default 0).
//
// The lights are built the way a render builds them, from scene JSON
// (parse_scene_text + build_scene, as tests/support/scene_support does),
// except the 512 x 256 lat-long map, which is made directly from texels (a
// synthetic sky with a gradient, a dim ground and a 3 x 3 texel sun of
// 5e4 W/(m^2 sr)); the real 256 x 128 HDR sky of scenes/bench/sky.hdr is
// loaded from its file. The scene (kSceneJson below): a floor at y = -0.5
// with 16 receivers on a 4 x 4 grid over x, z in [-1.5, 1.5] (normal +y);
//   point        (1, 2, 1), I 5 W/sr
//   spot         (0, 2.5, 0) pointing down, cone 40 deg, falloff from 30 deg
//   directional  along (0.3, -1, 0.2), E 3 W/m^2
//   sphere       centre (-0.6, 1.5, 0.2), radius 0.2
//   quad         1 x 0.6 m rectangle at y = 2.2, facing down (spherical
//                rectangle warp)
//   parallelogram 0.8 x 0.5 m sheared quad at y = 2 (two spherical triangles)
//   mesh         scenes/meshes/icosphere.obj (80 triangles, radius 0.3)
//   environment  constant 0.2 W/(m^2 sr) (cosine sampling for Best)
// Inputs: receiver i & 15 and u from 1024 precomputed uniform points.
// pdf_li and le take 1024 precomputed (receiver, wi, LightHit) queries made
// the way the integrator's BSDF rays make them: a Best sample's direction is
// traced through the scene (Scene::intersect) and kept when the first hit is
// this light; LightHit comes from that hit (environments: no hit). Items =
// calls; the label names the routine (a "distinct_queries" counter says how
// many of the 1024 queries are distinct: fewer only when 2^20 attempts did
// not find 1024 that reach the light). Failed samples (the receiver sees a
// mesh triangle from behind, a point outside the spot's cone) count as calls:
// they are part of what a renderer pays; a "valid_fraction" counter gives the
// share of the 1024 inputs that return a sample.
//
// Run:
//   build/radiant_bench --benchmark_filter='^BM_MicroLight'
//   build/radiant_bench --benchmark_filter='^BM_Micro' --benchmark_out=micro.json --benchmark_out_format=json
//   /usr/bin/python3 bench/micro/micro_table.py micro.json
#include <radiant/light.h>
#include <radiant/scene.h>
#include <radiant/scene_file.h>
#include <radiant/scene_loader.h>

#include "lights/environment.h"

#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <memory>
#include <random>
#include <string>
#include <vector>

namespace radiant {
namespace {

constexpr size_t kCount = 1024;  // inputs per case (a power of two)
constexpr size_t kMask = kCount - 1;
constexpr size_t kReceiverMask = 15;  // 16 receivers
constexpr double kMinTime = 0.05;  // seconds per case

const char* const kSceneJson = R"({
  "camera": {"position": [0, 1, 4], "look_at": [0, 0.5, 0], "fov_y": 40, "resolution": [16, 16]},
  "materials": {"floor": {"type": "lambert", "albedo": 0.5}},
  "shapes": [
    {"type": "quad", "corner": [-3, -0.5, 3], "edge_u": [6, 0, 0], "edge_v": [0, 0, -6], "material": "floor"}
  ],
  "lights": [
    {"type": "point", "position": [1, 2, 1], "intensity": 5},
    {"type": "spot", "position": [0, 2.5, 0], "direction": [0, -1, 0], "intensity": 20,
     "cone_angle": 40, "falloff_start": 30},
    {"type": "directional", "direction": [0.3, -1, 0.2], "irradiance": 3},
    {"type": "sphere", "center": [-0.6, 1.5, 0.2], "radius": 0.2, "radiance": 10},
    {"type": "quad", "corner": [-0.5, 2.2, -0.8], "edge_u": [1, 0, 0], "edge_v": [0, 0, 0.6], "radiance": 8},
    {"type": "quad", "corner": [0.4, 2.0, 0.6], "edge_u": [0.8, 0, 0], "edge_v": [0.3, 0, 0.5], "radiance": 8},
    {"type": "mesh", "file": "meshes/icosphere.obj", "radiance": [0.5, 2, 4]},
    {"type": "environment", "radiance": 0.2}
  ]
})";

const char* const kSkyJson = R"({
  "camera": {"position": [0, 1, 4], "look_at": [0, 0.5, 0], "fov_y": 40, "resolution": [16, 16]},
  "materials": {"floor": {"type": "lambert", "albedo": 0.5}},
  "shapes": [
    {"type": "quad", "corner": [-3, -0.5, 3], "edge_u": [6, 0, 0], "edge_v": [0, 0, -6], "material": "floor"}
  ],
  "lights": [{"type": "environment", "file": "bench/sky.hdr", "scale": 1}]
})";

// Which light a case measures: a light of one of the two scenes, or the
// synthetic map (scene -1).
struct LightId {
  const char* label;
  int scene;
  int index;
  bool delta;
};

constexpr std::array<LightId, 10> kLights = {{
    {"point", 0, 0, true},
    {"spot", 0, 1, true},
    {"directional", 0, 2, true},
    {"sphere", 0, 3, false},
    {"quad/rectangle", 0, 4, false},
    {"quad/parallelogram", 0, 5, false},
    {"mesh/icosphere80", 0, 6, false},
    {"environment/constant", 0, 7, false},
    {"environment/map512x256", -1, 0, false},
    {"environment/sky_hdr256x128", 1, 0, false},
}};

Scene scene_from_text(const char* text) {
  return build_scene(
      parse_scene_text(text, "micro_light_bench.json", std::filesystem::path(RADIANT_SOURCE_DIR) / "scenes"));
}

std::unique_ptr<EnvironmentLight> synthetic_map(int w, int h) {
  std::vector<Rgb> texels(size_t(w) * h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const float v = (y + 0.5f) / h;
      Rgb c = v < 0.5f ? Rgb(0.3f, 0.5f, 1.0f) * (0.4f + 1.2f * (0.5f - v)) : Rgb(0.05f, 0.04f, 0.03f);
      if (std::abs(x - w / 3) <= 1 && std::abs(y - h / 5) <= 1) c = Rgb(5e4f);
      texels[size_t(y) * w + x] = c;
    }
  }
  auto light = std::make_unique<EnvironmentLight>(w, h, std::move(texels));
  light->set_scene_bounds(Vec3(0.0f), 5.0f);
  return light;
}

struct Query {
  ShadingPoint sp;
  Vec3 wi;
  LightHit hit;
};

struct Fixture {
  std::array<Scene, 2> scenes;
  std::unique_ptr<EnvironmentLight> map;
  std::vector<ShadingPoint> receivers;
  std::vector<Vec2> u;

  const Light& light(const LightId& id) const {
    return id.scene < 0 ? static_cast<const Light&>(*map) : *scenes[id.scene].lights[id.index];
  }
  const Scene& scene_of(const LightId& id) const { return scenes[id.scene < 0 ? 0 : id.scene]; }
};

const Fixture& fixture() {
  static const Fixture f = [] {
    Fixture out;
    out.scenes[0] = scene_from_text(kSceneJson);
    out.scenes[1] = scene_from_text(kSkyJson);
    out.map = synthetic_map(512, 256);
    for (int i = 0; i < 16; ++i) {
      ShadingPoint sp;
      sp.p = Vec3(-1.5f + float(i % 4), -0.5f, -1.5f + float(i / 4));
      sp.n = sp.ng = Vec3(0.0f, 1.0f, 0.0f);
      out.receivers.push_back(sp);
    }
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> uni(0.0f, 1.0f);
    out.u.resize(kCount);
    for (Vec2& p : out.u) p = glm::min(Vec2(uni(rng), uni(rng)), Vec2(kOneMinusEpsilon));
    return out;
  }();
  return f;
}

// kCount queries a BSDF ray would make of the light: Best samples traced
// through the scene, kept when they reach this light first.
std::vector<Query> make_queries(const LightId& id, size_t* distinct) {
  const Fixture& f = fixture();
  const Light& light = f.light(id);
  const Scene& scene = f.scene_of(id);
  const int index = id.scene < 0 ? -1 : id.index;
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> uni(0.0f, 1.0f);
  std::vector<Query> out;
  for (int attempt = 0; attempt < 1 << 20 && out.size() < kCount; ++attempt) {
    const ShadingPoint& sp = f.receivers[size_t(attempt) & kReceiverMask];
    const auto s = light.sample_li(sp, Vec2(std::min(uni(rng), kOneMinusEpsilon), std::min(uni(rng), kOneMinusEpsilon)),
                                   LightStrategy::Best);
    if (!s || !(s->pdf > 0.0f)) continue;
    Query q{sp, s->wi, LightHit{}};
    if (!light.is_environment()) {
      const auto hit = scene.intersect(scene.spawn_ray(sp, s->wi));
      if (!hit || hit->light != index) continue;
      q.hit = hit->light_hit();
      q.hit.dist = glm::distance(sp.p, hit->p);
    } else if (index >= 0) {
      // An environment is seen only by rays that escape.
      if (scene.intersect(scene.spawn_ray(sp, s->wi))) continue;
    }
    out.push_back(q);
  }
  if (out.empty()) out.push_back({f.receivers[0], Vec3(0, 1, 0), LightHit{}});
  *distinct = out.size();
  for (size_t i = 0; out.size() < kCount; ++i) out.push_back(out[i]);
  return out;
}

enum class Op { Sample, Pdf, Le };

const char* strategy_name(LightStrategy s) { return s == LightStrategy::Best ? "best" : "area"; }

void bench_light(benchmark::State& state, int which, Op op, LightStrategy strategy) {
  const LightId& id = kLights[which];
  const Fixture& f = fixture();
  const Light* light = &f.light(id);
  std::string label = std::string("light ") + id.label;
  size_t i = 0;
  if (op == Op::Sample) {
    const ShadingPoint* receivers = f.receivers.data();
    const Vec2* u = f.u.data();
    int valid = 0;
    for (size_t k = 0; k < kCount; ++k) valid += light->sample_li(receivers[k & kReceiverMask], u[k], strategy) ? 1 : 0;
    state.counters["valid_fraction"] = double(valid) / double(kCount);
    for (auto _ : state) {
      benchmark::DoNotOptimize(light->sample_li(receivers[i & kReceiverMask], u[i], strategy));
      i = (i + 1) & kMask;
    }
    label += id.delta ? std::string(" sample_li") : std::string(" sample_li ") + strategy_name(strategy);
  } else {
    static std::array<std::vector<Query>, kLights.size()> cache;
    static std::array<size_t, kLights.size()> distinct{};
    if (cache[which].empty()) cache[which] = make_queries(id, &distinct[which]);
    const std::vector<Query>& queries = cache[which];
    state.counters["distinct_queries"] = double(distinct[which]);
    if (op == Op::Pdf) {
      for (auto _ : state) {
        const Query& q = queries[i];
        benchmark::DoNotOptimize(light->pdf_li(q.sp, q.wi, q.hit, strategy));
        i = (i + 1) & kMask;
      }
      label += std::string(" pdf_li ") + strategy_name(strategy);
    } else {
      for (auto _ : state) {
        const Query& q = queries[i];
        benchmark::DoNotOptimize(light->le(q.wi, q.hit));
        i = (i + 1) & kMask;
      }
      label += " le";
    }
  }
  state.SetItemsProcessed(int64_t(state.iterations()));
  state.SetLabel(label);
}

const bool kRegistered = [] {
  for (int k = 0; k < int(kLights.size()); ++k) {
    const std::string base = std::string("BM_MicroLight/") + kLights[k].label;
    const auto reg = [&](const std::string& what, Op op, LightStrategy s) {
      benchmark::RegisterBenchmark((base + "/" + what).c_str(), bench_light, k, op, s)->MinTime(kMinTime);
    };
    if (kLights[k].delta) {
      reg("sample_li", Op::Sample, LightStrategy::Best);
      continue;
    }
    reg("sample_li/best", Op::Sample, LightStrategy::Best);
    reg("sample_li/area", Op::Sample, LightStrategy::Area);
    reg("pdf_li/best", Op::Pdf, LightStrategy::Best);
    reg("pdf_li/area", Op::Pdf, LightStrategy::Area);
    reg("le", Op::Le, LightStrategy::Best);
  }
  return true;
}();

}  // namespace
}  // namespace radiant
