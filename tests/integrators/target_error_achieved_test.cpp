// --target-error keeps its promise (docs/long_renders.md): the error an
// adaptive render achieves, measured against a converged reference, lands
// near the target, not well below it. Before the stopping rule accounted for
// the error estimate's own uncertainty, 8 replicates (7 degrees of freedom)
// made the pixels that stopped those whose error was underestimated, and the
// achieved error was 1.6-1.9x the target.
//
// The achieved figure is the estimate of the mean over pixels of the true
// relative standard error, the quantity the target bounds:
// sqrt(pi / 2) x mean_i |lum(a_i) - lum(ref_i)| / lum(ref_i), since
// E|e| = sqrt(2 / pi) sigma for a normal error e.
#include <radiant/render.h>

#include "support/scene_support.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

namespace radiant::test {
namespace {

// A floor and an occluder under a quad light, and a glossy sphere: lit
// pixels, penumbra, umbra and a highlight.
const char* kScene = R"({"camera": {"position": [0, 1.6, 1.8], "look_at": [0, 0.1, 0], "fov_y": 45, "resolution": [32, 32]},
  "materials": {"m": {"type": "lambert", "albedo": [0.8, 0.6, 0.4]},
                "gloss": {"type": "phong", "diffuse": 0.2, "specular": 0.5, "exponent": 30}},
  "shapes": [{"type": "quad", "corner": [-1.5, 0, -1.5], "edge_u": [0, 0, 3], "edge_v": [3, 0, 0], "material": "m"},
             {"type": "quad", "corner": [-0.5, 0.4, -0.3], "edge_u": [0, 0, 0.4], "edge_v": [0.4, 0, 0], "material": "m"},
             {"type": "sphere", "center": [0.45, 0.3, 0.2], "radius": 0.3, "material": "gloss"}],
  "lights": [{"type": "quad", "corner": [-0.4, 1.2, -0.4], "edge_u": [0.8, 0, 0], "edge_v": [0, 0, 0.8], "radiance": 4}]})";

double lum(const Vec3d& c) { return 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2]; }

// Mean over the pixels the film reports a relative error for of the true
// relative error's estimate (above); the reference must be far better.
double achieved_relative_error(const Film& film, const Film& ref) {
  double sum = 0.0;
  size_t n = 0;
  for (size_t i = 0; i < film.pixel_count(); ++i) {
    const double r = lum(ref.pixel(i).radiance.mean);
    if (film.relative_error(i) < 0.0 || !(r > 1e-3)) continue;
    sum += std::abs(lum(film.pixel(i).radiance.mean) - r) / r;
    ++n;
  }
  return std::sqrt(std::numbers::pi / 2.0) * sum / double(n);
}

struct Outcome {
  double achieved, reported, spp;
};

Outcome adaptive(const Scene& scene, SamplerType sampler, double target, int min_spp, uint64_t seed, const Film& ref) {
  RenderOptions o;
  o.sampler = sampler;
  o.spp = 1 << 16;
  o.seed = seed;
  o.quiet = true;
  o.cv_samples = CvSamples::Fixed;  // see below
  RenderControl control;
  control.target_error = target;
  control.min_spp = min_spp;
  const Film film(scene.camera.width(), scene.camera.height(), {}, effective_replicates(o.sampler, o.replicates));
  const RenderResult r = render_film(scene, o, film, control);
  return {achieved_relative_error(r.film, ref), r.film.mean_relative_error(),
          double(r.film.total_samples()) / double(r.film.pixel_count())};
}

// Measured (seeds 11-14, target 0.02): the achieved error over the target
// was 0.81-0.98 at --min-spp 16 and 1.03-1.17 at --min-spp 8 for the three
// samplers. The rule on the plain estimate gave 1.00-1.21 and 1.23-1.47
// (the break tried: upper_bound_factor returning 1 fails at --min-spp 8).
// The renders keep a fixed control-variate n: with the default rule, which
// is adaptive n on this one-light scene, the same runs achieved 0.74-0.93
// of the target at --min-spp 16 and 0.97-1.09 at --min-spp 8 (stopping
// late, never early): more light samples per camera sample make the
// replicate means more normal and the selection effect the bound corrects
// smaller; fixed n = 16 lands as low (docs/long_renders.md).
TEST(TargetError, AchievedErrorLandsNearTheTarget) {
  const Scene scene = scene_from_json(kScene);
  RenderOptions ro;
  ro.sampler = SamplerType::Sobol;
  ro.spp = 8192;
  ro.seed = 999;
  ro.quiet = true;
  ro.cv_samples = CvSamples::Fixed;
  const RenderResult ref = render_film(scene, ro, Film(scene.camera.width(), scene.camera.height(), {}, 8));
  const double target = 0.02;
  for (int min_spp : {16, 8}) {
    for (SamplerType sampler : {SamplerType::Sobol, SamplerType::Stratified, SamplerType::Independent}) {
      for (uint64_t seed : {11u, 12u, 13u}) {
        const Outcome out = adaptive(scene, sampler, target, min_spp, seed, ref.film);
        std::printf("  min-spp %d %-11s seed %llu: achieved %.4f (x%.2f of the target), reported %.4f, %.0f spp\n",
                    min_spp, to_string(sampler).c_str(), static_cast<unsigned long long>(seed), out.achieved,
                    out.achieved / target, out.reported, out.spp);
        EXPECT_NEAR(out.achieved / target, 1.0, 0.2) << to_string(sampler) << " seed " << seed;
      }
    }
  }
}

}  // namespace
}  // namespace radiant::test
