// The ceiling: how fast Embree alone traces the rays a render traces, against
// radiant's own rays per second, in one run.
//
// For each scene the bench first builds the ray mix of a `mis` render
// (light_selection all): in 16x16 tiles and spp passes, the camera rays of the
// tile; at each surface hit one shadow ray per delta light facing the point,
// one shadow ray to a sample of each extended light and, when the scene has
// an extended light, one BSDF ray (cosine-distributed, a closest-hit query);
// like the renderer, no shadow ray for a light sample that carries no light. The rays are generated before any
// clock starts ("trivial shading": nothing is evaluated at the hits), then the
// same batches are traced with each of Embree's interfaces (TraceMode:
// rtcIntersect1/rtcOccluded1, 8- and 16-wide packets, 1M streams). The best
// variant is the ceiling. radiant renders the scene as `radiant render` does
// (its "render" block applied, then the bench's spp and threads; the signal
// flag and checkpoint timer of the command line set: cli_render) and gives two
// figures: the rays it counted (RenderStats) over the CPU time of the whole
// render() call at kSpp (film, passes, image: what a user waits for), and the
// per-sample rate, the extra rays of a kSpp render over a 1-spp render divided
// by the extra CPU time (the steady state, without the fixed costs both pay).
// Every rate is over CPU seconds (cpu_now), so other load on the machine does
// not lower it.
//   radiant_bench --benchmark_filter=Ceiling
// Extra scenes (e.g. the generated 1M-triangle mesh): RADIANT_CEILING_SCENES
// = "path.json[,path.json...]"; RADIANT_CEILING_THREADS = N (default 1);
// RADIANT_CEILING_STANDARD=0 leaves the standard scenes out (only the extra
// ones: bench/run_perf.sh's all-thread run of the point-light box).
#include <radiant/hash.h>
#include <radiant/integrator.h>
#include <radiant/render.h>
#include <radiant/sampling.h>
#include <radiant/scene_file.h>
#include <radiant/scene_loader.h>

#include <benchmark/benchmark.h>
#include <embree3/rtcore.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <atomic>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

namespace radiant {
namespace {

constexpr int kTile = 16;
constexpr int kSpp = 8;

// One tile pass: its camera rays, then the secondary rays they lead to.
struct Batch {
  std::vector<Ray> camera, shadow, bsdf;
};

float unit(uint64_t h, int k) { return bits_to_unit_float(uint32_t(h >> (k * 16))); }

std::vector<Batch> make_ray_mix(const Scene& scene) {
  const int w = scene.camera.width(), h = scene.camera.height();
  std::vector<Batch> batches;
  std::vector<RayHit> raw;
  // A render samples the BSDF only for extended lights: a scene lit by delta
  // lights alone (the point-light box) traces camera and shadow rays only.
  bool extended = false;
  for (const auto& light : scene.lights) extended = extended || !light->is_delta();
  for (int y0 = 0; y0 < h; y0 += kTile)
    for (int x0 = 0; x0 < w; x0 += kTile)
      for (int s = 0; s < kSpp; ++s) {
        Batch b;
        for (int y = y0; y < std::min(y0 + kTile, h); ++y)
          for (int x = x0; x < std::min(x0 + kTile, w); ++x) {
            const uint64_t r = hash_values(uint32_t(x), uint32_t(y), uint32_t(s));
            b.camera.push_back(scene.camera.generate_ray(Vec2(float(x) + unit(r, 0), float(y) + unit(r, 1))));
          }
        std::vector<std::optional<SurfaceHit>> hits(b.camera.size());
        scene.intersect(b.camera, hits);
        for (size_t i = 0; i < hits.size(); ++i) {
          if (!hits[i] || !hits[i]->bsdf) continue;
          const ShadingPoint sp = hits[i]->shading_point();
          const uint64_t r = hash_values(uint64_t(i), uint32_t(s), uint32_t(batches.size()));
          int k = 0;
          for (const auto& light : scene.lights) {
            const auto ls = light->sample_li(sp, Vec2(unit(r, k % 4), unit(r, (k + 1) % 4)), LightStrategy::Best);
            ++k;
            if (!ls || !(ls->pdf > 0.0f) || is_black(ls->li) || glm::dot(ls->wi, sp.ng) <= 0.0f) continue;
            b.shadow.push_back(scene.shadow_ray(sp, ls->wi, ls->dist));
          }
          if (!extended) continue;
          const Frame frame = Frame::from_normal(sp.n);
          const Vec3 wi = frame.to_world(square_to_cosine_hemisphere(Vec2(unit(r, 2), unit(r, 3))));
          if (glm::dot(wi, sp.ng) > 0.0f) b.bsdf.push_back(scene.spawn_ray(sp, wi));
        }
        batches.push_back(std::move(b));
      }
  return batches;
}

struct MixCount {
  uint64_t camera = 0, shadow = 0, bsdf = 0;
  uint64_t total() const { return camera + shadow + bsdf; }
};

MixCount count(const std::vector<Batch>& batches) {
  MixCount c;
  for (const Batch& b : batches) {
    c.camera += b.camera.size();
    c.shadow += b.shadow.size();
    c.bsdf += b.bsdf.size();
  }
  return c;
}

// CPU seconds of the whole process (all its threads). Every figure of this
// bench is rays over CPU seconds: on a shared machine, wall time also counts
// the time other processes held the cores; CPU time does not (with one
// thread, the default, it equals the wall time of an idle machine).
double cpu_now() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

// CPU seconds to trace every batch with one interface, tiles spread over the
// threads like the renderer's.
double trace_mix(const EmbreeScene& accel, const std::vector<Batch>& batches, TraceMode mode) {
  const double start = cpu_now();
  tbb::parallel_for(size_t(0), batches.size(), [&](size_t t) {
    thread_local std::vector<RayHit> hits;
    thread_local std::vector<uint8_t> blocked;
    const Batch& b = batches[t];
    hits.resize(std::max(b.camera.size(), b.bsdf.size()));
    blocked.resize(b.shadow.size());
    accel.intersect(b.camera, std::span<RayHit>(hits.data(), b.camera.size()), mode, true);
    accel.occluded(b.shadow, blocked, mode);
    accel.intersect(b.bsdf, std::span<RayHit>(hits.data(), b.bsdf.size()), mode, false);
    benchmark::DoNotOptimize(hits.data());
    benchmark::DoNotOptimize(blocked.data());
  });
  return cpu_now() - start;
}

// The price of RTC_SCENE_FLAG_ROBUST: the scene's surfaces in two bare Embree
// scenes, with and without the flag (the same geometry, masks and build
// quality as src/accel/embree_scene.cpp), the whole mix traced one ray at a
// time through each. The only Embree calls outside src/accel/: they measure
// a flag radiant's EmbreeScene does not expose.
struct BareScene {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  BareScene(const Scene& s, RTCSceneFlags flags) {
    device = rtcNewDevice(nullptr);
    scene = rtcNewScene(device);
    rtcSetSceneBuildQuality(scene, RTC_BUILD_QUALITY_HIGH);
    rtcSetSceneFlags(scene, flags);
    for (const Surface& surf : s.surfaces) {
      const unsigned mask = surf.light >= 0 ? (kMaskSurface | kMaskEmitter) : kMaskSurface;
      RTCGeometry g;
      if (surf.kind == Surface::Kind::Triangles) {
        g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
        rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, surf.mesh->positions.data(), 0,
                                   sizeof(Vec3), surf.mesh->positions.size());
        rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, surf.mesh->indices.data(), 0,
                                   3 * sizeof(uint32_t), surf.mesh->triangle_count());
      } else {
        g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_SPHERE_POINT);
        auto* v = static_cast<float*>(
            rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4, 4 * sizeof(float), 1));
        const float data[4] = {surf.center.x, surf.center.y, surf.center.z, surf.radius};
        std::memcpy(v, data, sizeof data);
      }
      rtcSetGeometryMask(g, mask);
      rtcCommitGeometry(g);
      rtcAttachGeometry(scene, g);
      rtcReleaseGeometry(g);
    }
    rtcCommitScene(scene);
  }
  ~BareScene() {
    rtcReleaseScene(scene);
    rtcReleaseDevice(device);
  }
  // Seconds for the whole mix; `misses` counts camera and BSDF rays that hit nothing.
  double trace(const std::vector<Batch>& batches, uint64_t& misses) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    misses = 0;
    const double start = cpu_now();
    for (const Batch& b : batches) {
      for (const auto* rays : {&b.camera, &b.bsdf})
        for (const Ray& r : *rays) {
          RTCRayHit rh{};
          rh.ray = {r.o.x, r.o.y, r.o.z, r.tnear, r.d.x, r.d.y, r.d.z, 0.0f, r.tfar, r.mask, 0, 0};
          rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
          rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
          rtcIntersect1(scene, &context, &rh);
          misses += rh.hit.geomID == RTC_INVALID_GEOMETRY_ID;
        }
      for (const Ray& r : b.shadow) {
        RTCRay ray{r.o.x, r.o.y, r.o.z, r.tnear, r.d.x, r.d.y, r.d.z, 0.0f, r.tfar, r.mask, 0, 0};
        rtcOccluded1(scene, &context, &ray);
        benchmark::DoNotOptimize(ray.tfar);
      }
    }
    return cpu_now() - start;
  }
};

// radiant's own rates on a scene, rays per CPU second (best of 3 renders each).
struct RadiantRate {
  double whole = 0.0;       // rays of a kSpp render over its whole render() call
  double per_sample = 0.0;  // (rays(kSpp) - rays(1)) / (cpu(kSpp) - cpu(1))
  RenderStats stats;        // of the kSpp render
};

// A render as `radiant render` runs one: with the SIGINT flag and the
// default 60 s checkpoint timer set, so that its passes are planned as the
// command line's are (a render nothing can look at before it ends takes a
// single pass: docs/long_renders.md), and the image and header made after.
RenderStats cli_render(const Scene& scene, const RenderOptions& o) {
  const std::atomic<bool> interrupted(false);
  RenderControl control;
  control.interrupt = &interrupted;
  control.checkpoint_seconds = 60.0;
  control.checkpoint = [](const Film&) {};
  const RenderResult r = render_film(
      scene, o, Film(scene.camera.width(), scene.camera.height(), {}, effective_replicates(o.sampler, o.replicates)),
      control);
  Image image = r.film.to_image(false);
  image.metadata = render_metadata(scene, o, r.film, r.end, r.stats);
  benchmark::DoNotOptimize(image.planes.data());
  return r.stats;
}

RadiantRate radiant_rate(const Scene& scene, RenderOptions o) {
  const auto best_of_3 = [&scene, &o](int spp, RenderStats& stats) {
    o.spp = spp;
    double t = 1e30;
    for (int r = 0; r < 3; ++r) {
      const double start = cpu_now();
      stats = cli_render(scene, o);
      t = std::min(t, cpu_now() - start);
    }
    return t;
  };
  RadiantRate rate;
  RenderStats one;
  const double t_one = best_of_3(1, one);
  const double t_all = best_of_3(kSpp, rate.stats);
  rate.whole = double(rate.stats.rays()) / t_all;
  if (t_all > t_one) rate.per_sample = double(rate.stats.rays() - one.rays()) / (t_all - t_one);
  return rate;
}

std::vector<std::string> ceiling_scenes() {
  const std::string root = std::string(RADIANT_SOURCE_DIR) + "/scenes/";
  std::vector<std::string> scenes;
  const char* standard = std::getenv("RADIANT_CEILING_STANDARD");
  if (!standard || std::strcmp(standard, "0") != 0)
    scenes = {root + "default.json", root + "bench/quad_occlusion.json", root + "bench/hdr_environment.json",
              root + "bench/glossy_phong.json"};
  if (const char* extra = std::getenv("RADIANT_CEILING_SCENES")) {
    std::stringstream ss(extra);
    std::string item;
    while (std::getline(ss, item, ','))
      if (!item.empty()) scenes.push_back(item);
  }
  return scenes;
}

std::string short_name(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
  return name.substr(0, name.rfind('.'));
}

void BM_Ceiling(benchmark::State& state) {
  const char* env_threads = std::getenv("RADIANT_CEILING_THREADS");
  const int threads = env_threads ? std::max(1, std::atoi(env_threads)) : 1;
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  const TraceMode modes[] = {TraceMode::Single, TraceMode::Packet8, TraceMode::Packet16, TraceMode::Stream};
  for (auto _ : state) {
    std::printf("\n  ceiling: %d thread(s), %d spp, rays per second (millions)\n", threads, kSpp);
    std::printf("  radiant: the scene's render block, whole = one %d-spp render() call, per-sample = %d spp minus 1 spp\n",
                kSpp, kSpp);
    std::printf("  %-18s %7s %7s %7s %7s %7s | %7s %6s | %7s %6s | %7s %7s %5s  %s\n", "scene", "single", "pack8",
                "pack16", "stream", "best", "whole", "frac", "per-spp", "frac", "robust1", "plain1", "cost",
                "mix c/s/b (bench | radiant), M");
    for (const std::string& path : ceiling_scenes()) {
      const SceneDescription desc = parse_scene_file(path);
      Scene scene = build_scene(desc);
      print_warnings(scene);
      if (scene.camera.width() * scene.camera.height() < 256 * 256) {
        // The standard bench scenes are 80x80; trace a bigger image of them.
        CameraDesc c = scene.camera.desc();
        c.width_px = 256;
        c.height_px = 256;
        scene.camera = Camera(c);
      }
      const std::vector<Batch> batches = make_ray_mix(scene);
      const MixCount mix = count(batches);
      const std::string name = short_name(path);
      double best = 0.0;
      std::vector<double> rps;
      for (TraceMode m : modes) {
        double t = 1e30;
        for (int r = 0; r < 3; ++r) t = std::min(t, trace_mix(scene.accel(), batches, m));
        rps.push_back(double(mix.total()) / t);
        best = std::max(best, rps.back());
        state.counters[name + "_" + to_string(m) + "_rays_per_s"] = rps.back();
      }
      // Single rays with and without RTC_SCENE_FLAG_ROBUST, best of 3 each.
      double t_robust = 1e30, t_plain = 1e30;
      uint64_t miss_robust = 0, miss_plain = 0;
      {
        const BareScene robust(scene, RTC_SCENE_FLAG_ROBUST), plain(scene, RTC_SCENE_FLAG_NONE);
        for (int r = 0; r < 3; ++r) {
          t_robust = std::min(t_robust, robust.trace(batches, miss_robust));
          t_plain = std::min(t_plain, plain.trace(batches, miss_plain));
        }
      }
      state.counters[name + "_robust_single_rays_per_s"] = double(mix.total()) / t_robust;
      state.counters[name + "_plain_single_rays_per_s"] = double(mix.total()) / t_plain;
      state.counters[name + "_robust_misses"] = double(miss_robust);
      state.counters[name + "_plain_misses"] = double(miss_plain);
      // radiant itself, on the same scene and threads, with the scene's own
      // settings as the command line reads them.
      RenderOptions o;
      apply_render_block(desc.render, o);
      o.threads = threads;
      o.quiet = true;
      const RadiantRate rate = radiant_rate(scene, o);
      const RenderStats& stats = rate.stats;
      state.counters[name + "_best_rays_per_s"] = best;
      state.counters[name + "_radiant_rays_per_s"] = rate.whole;
      state.counters[name + "_fraction"] = rate.whole / best;
      state.counters[name + "_radiant_per_sample_rays_per_s"] = rate.per_sample;
      state.counters[name + "_fraction_per_sample"] = rate.per_sample / best;
      std::printf("  %-18s %7.2f %7.2f %7.2f %7.2f %7.2f | %7.2f %5.1f%% | %7.2f %5.1f%% | %7.2f %7.2f %4.0f%%  "
                  "%.2f/%.2f/%.2f | %.2f/%.2f/%.2f  misses %llu/%llu\n",
                  name.c_str(), rps[0] * 1e-6, rps[1] * 1e-6, rps[2] * 1e-6, rps[3] * 1e-6, best * 1e-6,
                  rate.whole * 1e-6, 100.0 * rate.whole / best, rate.per_sample * 1e-6, 100.0 * rate.per_sample / best,
                  mix.total() / t_robust * 1e-6, mix.total() / t_plain * 1e-6, 100.0 * (t_robust / t_plain - 1.0),
                  mix.camera * 1e-6, mix.shadow * 1e-6, mix.bsdf * 1e-6, stats.camera_rays * 1e-6,
                  stats.shadow_rays * 1e-6, stats.bsdf_rays * 1e-6, (unsigned long long)miss_robust,
                  (unsigned long long)miss_plain);
    }
  }
}
BENCHMARK(BM_Ceiling)->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace radiant
