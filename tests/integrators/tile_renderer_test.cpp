// The tile renderer's hot path allocates nothing once its buffers have
// grown (docs/performance.md, "Batched tile pipeline"): a counting global
// operator new, switched on for this thread only, counts the allocations of
// the rounds after a warm-up. The scene exercises every queue and the rays
// traced on the spot: a point light, a quad light (deferred shadow rays),
// a sphere light (its own surface can stand in the way: traced at once), a
// glossy material and a Lambert one (mis direction samples, queued).
#include <gtest/gtest.h>

#include "integrators/estimator_support.h"
#include "integrators/tile_renderer.h"

#include <radiant/film.h>
#include <radiant/render.h>

#include <atomic>
#include <cstdlib>
#include <new>

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define RADIANT_COUNTING_NEW 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || __has_feature(memory_sanitizer)
#define RADIANT_COUNTING_NEW 0
#endif
#endif
#ifndef RADIANT_COUNTING_NEW
#define RADIANT_COUNTING_NEW 1
#endif

namespace {
// Allocations counted on the thread that set `t_counting`.
thread_local bool t_counting = false;
std::atomic<long> g_allocations{0};

void* counted(void* p) {
  if (!p) throw std::bad_alloc();
  if (t_counting) g_allocations.fetch_add(1, std::memory_order_relaxed);
  return p;
}
}  // namespace

#if RADIANT_COUNTING_NEW
// The replaceable global allocation functions (the sanitizers bring their
// own, so those builds skip the test).
void* operator new(std::size_t n) { return counted(std::malloc(n ? n : 1)); }
void* operator new[](std::size_t n) { return counted(std::malloc(n ? n : 1)); }
void* operator new(std::size_t n, std::align_val_t a) {
  const std::size_t align = static_cast<std::size_t>(a);
  return counted(std::aligned_alloc(align, (n + align - 1) / align * align));
}
void* operator new[](std::size_t n, std::align_val_t a) { return operator new(n, a); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
#endif

namespace radiant::test {
namespace {

const char* kEveryQueue = R"({
    "camera": {"type": "perspective", "position": [0, 1, 3], "look_at": [0, 0.5, 0], "up": [0, 1, 0],
               "fov_y": 50, "resolution": [16, 16]},
    "materials": {"matte": {"type": "lambert", "albedo": 0.6},
                  "glossy": {"type": "phong", "diffuse": 0.1, "specular": 0.5, "exponent": 30,
                             "variant": "normalized"}},
    "shapes": [{"type": "quad", "corner": [-2, 0, -2], "edge_u": [0, 0, 4], "edge_v": [4, 0, 0], "material": "matte"},
               {"type": "sphere", "center": [0.3, 0.4, 0], "radius": 0.4, "material": "glossy"},
               {"type": "sphere", "center": [-0.6, 0.3, 0.2], "radius": 0.3, "material": "matte"}],
    "lights": [{"type": "point", "position": [0.5, 2, 1], "intensity": 2},
               {"type": "quad", "corner": [-0.5, 2, -0.5], "edge_u": [1, 0, 0], "edge_v": [0, 0, 1], "radiance": 3},
               {"type": "sphere", "center": [-1, 1.2, 0.5], "radius": 0.2, "radiance": 5}]})";

void set_targets(Film& film, uint32_t target) {
  for (int y = 0; y < film.height(); ++y)
    for (int x = 0; x < film.width(); ++x) film.pixel(x, y).pass_target = target;
}

long allocations_after_warm_up(Estimator estimator, SamplerType sampler_type) {
  const Scene scene = scene_from_json(kEveryQueue);
  RenderOptions options = estimator_options(estimator, 16, sampler_type, 5);
  const auto integrator = make_integrator(scene, options);
  const auto sampler = make_sampler(options.sampler, options.spp, options.seed, options.replicates);
  Film film(16, 16, {});
  const RenderControl control;
  StopPolicy stop(control);
  TileRenderer tiles(scene, *integrator, *sampler, film);
  const TileRect tile{0, 0, 16, 16};
  // Warm-up: the buffers grow to a round's needs (a round is four samples
  // of each of the tile's pixels).
  set_targets(film, 4);
  EXPECT_EQ(tiles.render(film, tile, stop), 4u * 256u);
  // Counted: eight more samples a pixel, two more rounds.
  set_targets(film, 12);
  g_allocations = 0;
  t_counting = true;
  const uint64_t drawn = tiles.render(film, tile, stop);
  t_counting = false;
  EXPECT_EQ(drawn, 8u * 256u);
  return g_allocations.load();
}

TEST(TileRenderer, AllocatesNothingAfterWarmUp) {
  if (!RADIANT_COUNTING_NEW) GTEST_SKIP() << "the sanitizers replace operator new";
  // The counter sees this thread's allocations (a sanity check of the test).
  t_counting = true;
  auto* probe = new std::vector<int>(100);
  t_counting = false;
  delete probe;
  ASSERT_EQ(g_allocations.load(), 2);
  // auto and cv too: their closed forms keep their polygons on the stack
  // (analytic::Polygon), their light samples likewise (control_variates.cpp).
  for (Estimator e : {Estimator::Mis, Estimator::Bsdf, Estimator::Light, Estimator::Uniform, Estimator::Cv,
                      Estimator::Auto})
    EXPECT_EQ(allocations_after_warm_up(e, SamplerType::Sobol), 0) << to_string(e);
  EXPECT_EQ(allocations_after_warm_up(Estimator::Mis, SamplerType::Independent), 0) << "independent";
  EXPECT_EQ(allocations_after_warm_up(Estimator::Mis, SamplerType::Stratified), 0) << "stratified";
}

}  // namespace
}  // namespace radiant::test
