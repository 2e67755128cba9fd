// Micro-benchmarks of the sampling routines: every warp of
// include/radiant/sampling.h with its density and its inverse, the
// solid-angle warps of include/radiant/spherical.h (spherical rectangle and
// triangle: construction from a viewpoint, sample, invert, solid angle; the
// float rectangle SphericalRectangleF from its cached frame),
// Distribution1D / Distribution2D sampling and densities at the sizes the
// renderer meets (a light selection of 8, a mesh light of 80 triangles, a
// 512-bin row, a 512 x 256 environment map), and power_heuristic.
//
// Every case times one call per benchmark iteration (items = calls, so
// items_per_second is calls per second and 1e9 / items_per_second the cost of
// one call in ns) and labels itself with the routine's name. The inputs come
// from arrays of 1024 precomputed uniform numbers (or directions, points),
// cycled through, so neither the random number generator nor the loop is
// what is measured; DoNotOptimize keeps every result alive.
//
// Run (all micro-benchmarks, a few seconds each file):
//   build/radiant_bench --benchmark_filter='^BM_MicroSampling'
//   build/radiant_bench --benchmark_filter='^BM_Micro' --benchmark_out=micro.json --benchmark_out_format=json
//   /usr/bin/python3 bench/micro/micro_table.py micro.json
#include <radiant/sampling.h>
#include <radiant/spherical.h>

#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

namespace radiant {
namespace {

constexpr size_t kCount = 1024;  // inputs per case (a power of two)
constexpr size_t kMask = kCount - 1;
constexpr double kMinTime = 0.05;  // seconds per case

std::vector<Vec2> uniform_points(uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> uni(0.0f, 1.0f);
  std::vector<Vec2> u(kCount);
  for (Vec2& p : u) {
    p.x = std::min(uni(rng), kOneMinusEpsilon);
    p.y = std::min(uni(rng), kOneMinusEpsilon);
  }
  return u;
}

const std::vector<Vec2>& points() {
  static const std::vector<Vec2> u = uniform_points(1);
  return u;
}

// Runs f(i) once per iteration over the precomputed inputs i = 0..kCount-1.
template <typename F>
void run(benchmark::State& state, const std::string& label, F&& f) {
  size_t i = 0;
  for (auto _ : state) {
    auto r = f(i);
    benchmark::DoNotOptimize(r);
    i = (i + 1) & kMask;
  }
  state.SetItemsProcessed(int64_t(state.iterations()));
  state.SetLabel(label);
}

// Registers BM_MicroSampling/<routine>, labelled "sampling <routine>". The
// setup (inputs, tables) is built once, on the case's first run, so a filter
// that skips the micro set costs nothing.
template <typename Setup>
void add(const std::string& routine, Setup setup) {
  auto cache = std::make_shared<std::optional<decltype(setup())>>();
  benchmark::RegisterBenchmark(("BM_MicroSampling/" + routine).c_str(),
                               [routine, setup, cache](benchmark::State& state) {
                                 if (!*cache) cache->emplace(setup());
                                 run(state, "sampling " + routine, **cache);
                               })
      ->MinTime(kMinTime);
}

// Inputs derived from the uniform points by a function, computed once.
template <typename T, typename G>
std::vector<T> derived(G g) {
  std::vector<T> out(kCount);
  for (size_t i = 0; i < kCount; ++i) out[i] = g(points()[i]);
  return out;
}

// Weights of a synthetic sky: a smooth gradient over the upper half, a dim
// ground, and a bright 3 x 3 texel sun, the shape of a real HDR map.
std::vector<float> sky_weights(int w, int h) {
  std::vector<float> out(size_t(w) * h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const float v = (y + 0.5f) / h;
      float value = v < 0.5f ? 0.3f + 0.7f * (0.5f - v) : 0.05f;
      if (std::abs(x - w / 3) <= 1 && std::abs(y - h / 5) <= 1) value = 5e4f;
      out[size_t(y) * w + x] = value * std::sin(kPi * v);
    }
  }
  return out;
}

std::vector<float> random_weights(int n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> uni(0.0f, 1.0f);
  std::vector<float> out(n);
  for (float& x : out) x = 0.01f + uni(rng) * uni(rng);
  return out;
}

void register_warps() {
  // Hemisphere, sphere, disk.
  add("uniform_hemisphere", [] { return [](size_t i) { return square_to_uniform_hemisphere(points()[i]); }; });
  add("uniform_hemisphere_pdf", [] {
    auto w = derived<Vec3>(square_to_uniform_hemisphere);
    return [w](size_t i) { return uniform_hemisphere_pdf(w[i]); };
  });
  add("uniform_hemisphere_to_square", [] {
    auto w = derived<Vec3>(square_to_uniform_hemisphere);
    return [w](size_t i) { return uniform_hemisphere_to_square(w[i]); };
  });
  add("uniform_sphere", [] { return [](size_t i) { return square_to_uniform_sphere(points()[i]); }; });
  add("uniform_sphere_pdf", [] { return [](size_t) { return uniform_sphere_pdf(); }; });
  add("uniform_sphere_to_square", [] {
    auto w = derived<Vec3>(square_to_uniform_sphere);
    return [w](size_t i) { return uniform_sphere_to_square(w[i]); };
  });
  add("concentric_disk", [] { return [](size_t i) { return square_to_concentric_disk(points()[i]); }; });
  add("cosine_hemisphere", [] { return [](size_t i) { return square_to_cosine_hemisphere(points()[i]); }; });
  add("cosine_hemisphere_pdf", [] {
    auto w = derived<Vec3>(square_to_cosine_hemisphere);
    return [w](size_t i) { return cosine_hemisphere_pdf(w[i]); };
  });
  add("cosine_hemisphere_to_square", [] {
    auto w = derived<Vec3>(square_to_cosine_hemisphere);
    return [w](size_t i) { return cosine_hemisphere_to_square(w[i]); };
  });

  // Cone (a sphere light of radius 0.2 at 2 m: 1 - cos = 0.005) and the
  // power-cosine lobe (exponent 40, a glossy Phong).
  constexpr float kOneMinusCos = 0.005f;
  constexpr float kExponent = 40.0f;
  add("uniform_cone", [] { return [](size_t i) { return square_to_uniform_cone(points()[i], kOneMinusCos); }; });
  add("uniform_cone_pdf", [] { return [](size_t) { return uniform_cone_pdf(kOneMinusCos); }; });
  add("uniform_cone_to_square", [] {
    auto w = derived<Vec3>([](Vec2 u) { return square_to_uniform_cone(u, kOneMinusCos); });
    return [w](size_t i) { return uniform_cone_to_square(w[i], kOneMinusCos); };
  });
  add("power_cosine", [] { return [](size_t i) { return square_to_power_cosine(points()[i], kExponent); }; });
  add("power_cosine_pdf", [] {
    auto w = derived<Vec3>([](Vec2 u) { return square_to_power_cosine(u, kExponent); });
    return [w](size_t i) { return power_cosine_pdf(w[i], kExponent); };
  });
  add("power_cosine_to_square", [] {
    auto w = derived<Vec3>([](Vec2 u) { return square_to_power_cosine(u, kExponent); });
    return [w](size_t i) { return power_cosine_to_square(w[i], kExponent); };
  });

  // Triangle barycentrics.
  add("uniform_triangle", [] { return [](size_t i) { return square_to_uniform_triangle(points()[i]); }; });
  add("uniform_triangle_to_square", [] {
    auto b = derived<Vec2>(square_to_uniform_triangle);
    return [b](size_t i) { return uniform_triangle_to_square(b[i]); };
  });

  // MIS weight, over pdf pairs spread over six decades.
  add("power_heuristic", [] {
    auto pdfs = derived<Vec2>(
        [](Vec2 u) { return Vec2(std::pow(10.0f, 6.0f * u.x - 3.0f), std::pow(10.0f, 6.0f * u.y - 3.0f)); });
    return [pdfs](size_t i) { return power_heuristic(1.0f, pdfs[i].x, 1.0f, pdfs[i].y); };
  });
}

// Viewpoints spread over a floor below a 1 x 0.6 m emitter at 2.2 m height
// (the quad light of scenes/envmaps/all_lights.json), as a quad light sees them.
std::vector<Vec3> viewpoints() {
  return derived<Vec3>([](Vec2 u) { return Vec3(4.0f * u.x - 2.0f, 0.0f, 4.0f * u.y - 2.0f); });
}

void register_spherical() {
  const Vec3 corner(-0.5f, 2.2f, -0.8f), ex(1.0f, 0.0f, 0.0f), ey(0.0f, 0.0f, 0.6f);
  // Rectangle: construction per viewpoint (what a quad light does per
  // sample), then the warp alone and its inverse from one viewpoint.
  add("spherical_rectangle_construct", [=] {
    auto o = viewpoints();
    return [=](size_t i) { return SphericalRectangle(o[i], corner, ex, ey).solid_angle(); };
  });
  add("spherical_rectangle_construct_sample", [=] {
    auto o = viewpoints();
    return [=](size_t i) { return SphericalRectangle(o[i], corner, ex, ey).sample(points()[i]); };
  });
  add("spherical_rectangle_sample", [=] {
    auto rect = std::make_shared<SphericalRectangle>(Vec3(0.3f, 0.0f, 0.4f), corner, ex, ey);
    return [=](size_t i) { return rect->sample(points()[i]); };
  });
  add("spherical_rectangle_invert", [=] {
    auto rect = std::make_shared<SphericalRectangle>(Vec3(0.3f, 0.0f, 0.4f), corner, ex, ey);
    auto p = derived<Vec3>([&](Vec2 u) { return rect->sample(u); });
    return [=](size_t i) { return rect->invert(p[i]); };
  });

  // The float rectangle (what a quad light uses): the frame is built once,
  // the solid angle alone (pdf_li), construction and sample per viewpoint
  // (sample_li), and the share of the float path the viewpoints take.
  const auto frame = std::make_shared<RectangleFrame>(corner, ex, ey);
  add("spherical_rectangle_f_solid_angle", [=] {
    auto o = viewpoints();
    return [=](size_t i) { return rectangle_solid_angle(*frame, o[i]); };
  });
  add("spherical_rectangle_f_construct_sample", [=] {
    auto o = viewpoints();
    return [=](size_t i) { return SphericalRectangleF(*frame, o[i]).sample(points()[i]); };
  });

  // Triangle: one of the rectangle's halves.
  const Vec3 p0 = corner, p1 = corner + ex, p2 = corner + ex + ey;
  add("spherical_triangle_from_points", [=] {
    auto o = viewpoints();
    return [=](size_t i) { return SphericalTriangle::from_points(o[i], p0, p1, p2).solid_angle(); };
  });
  add("spherical_triangle_from_points_sample", [=] {
    auto o = viewpoints();
    return [=](size_t i) { return SphericalTriangle::from_points(o[i], p0, p1, p2).sample(points()[i]); };
  });
  add("spherical_triangle_sample", [=] {
    auto tri = std::make_shared<SphericalTriangle>(SphericalTriangle::from_points(Vec3(0.3f, 0.0f, 0.4f), p0, p1, p2));
    return [=](size_t i) { return tri->sample(points()[i]); };
  });
  add("spherical_triangle_invert", [=] {
    auto tri = std::make_shared<SphericalTriangle>(SphericalTriangle::from_points(Vec3(0.3f, 0.0f, 0.4f), p0, p1, p2));
    auto w = derived<Vec3>([&](Vec2 u) { return tri->sample(u); });
    return [=](size_t i) { return tri->invert(w[i]); };
  });
  add("triangle_solid_angle", [=] {
    auto o = viewpoints();
    return [=](size_t i) { return triangle_solid_angle(o[i], p0, p1, p2); };
  });
}

void register_distributions() {
  // 1D: light selection (8), mesh light triangles (80), one map row (512),
  // and a whole map flattened (131072, the worst case of a binary search).
  for (int n : {8, 80, 512, 131072}) {
    const std::string size = std::to_string(n);
    auto make = [n] { return std::make_shared<Distribution1D>(random_weights(n, 7)); };
    add("distribution1d_sample_discrete/n=" + size, [make] {
      auto d = make();
      return [d](size_t i) {
        float p;
        return d->sample_discrete(points()[i].x, &p) + p;
      };
    });
    add("distribution1d_sample_continuous/n=" + size, [make] {
      auto d = make();
      return [d](size_t i) {
        float p;
        int bin;
        return d->sample_continuous(points()[i].x, &p, &bin) + p;
      };
    });
    add("distribution1d_pdf_continuous/n=" + size, [make] {
      auto d = make();
      return [d](size_t i) { return d->pdf_continuous(points()[i].x); };
    });
    add("distribution1d_probability/n=" + size, [make, n] {
      auto d = make();
      return [d, n](size_t i) { return d->probability(int(points()[i].x * n)); };
    });
  }
  // 2D: a 512 x 256 environment map (sky with a sun), and a 64 x 32 one.
  for (auto [w, h] : {std::array<int, 2>{512, 256}, std::array<int, 2>{64, 32}}) {
    const std::string size = std::to_string(w) + "x" + std::to_string(h);
    auto make = [w = w, h = h] { return std::make_shared<Distribution2D>(sky_weights(w, h), w, h); };
    add("distribution2d_sample/" + size, [make] {
      auto d = make();
      return [d](size_t i) {
        float p;
        const Vec2 uv = d->sample(points()[i], &p);
        return uv.x + uv.y + p;
      };
    });
    add("distribution2d_pdf/" + size, [make] {
      auto d = make();
      return [d](size_t i) { return d->pdf(points()[i]); };
    });
  }
}

const bool kRegistered = [] {
  register_warps();
  register_spherical();
  register_distributions();
  return true;
}();

}  // namespace
}  // namespace radiant
