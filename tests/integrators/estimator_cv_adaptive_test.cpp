// Adaptive control-variate samples (--cv-samples adaptive, docs/estimators.md):
// a pixel sample takes the wide n where the pixel's earlier samples in other
// replicates saw penumbra. Unbiased on fully lit, fully shadowed and penumbra
// receivers under quad and sphere lights (t-tests with their power shown,
// and over seeds with sobol replicates), exact where fully lit, the same
// image for any thread count, and the same bits after an interruption inside
// a pass and a resume through the checkpoint's state channels.
#include <radiant/error.h>
#include <radiant/film.h>
#include <radiant/render.h>

#include <gtest/gtest.h>

#include "integrators/control_variates.h"
#include "integrators/cv_receiver.h"
#include "integrators/estimator_support.h"

#include <atomic>
#include <cstring>

namespace radiant::test {
namespace {

using namespace cv_receiver;
constexpr double kAlpha = 1e-4;

RenderOptions adaptive_options(int spp, SamplerType sampler, uint64_t seed, bool adaptive = true) {
  RenderOptions o = estimator_options(Estimator::Auto, spp, sampler, seed);
  o.cv_samples = adaptive ? CvSamples::Adaptive : CvSamples::Fixed;
  return o;
}

// The default rule, auto: adaptive where exactly one light of the scene can
// take the wide n (extended, not an environment, with a control variate on
// some material), fixed otherwise; fixed and adaptive as asked; and neither
// where the adaptive rule cannot run (mis, no shadows, one sobol replicate).
TEST(CvSamplesAuto, AdaptiveWhereOneLightCanWidenFixedOtherwise) {
  const std::string sky = R"({"type": "environment", "radiance": 1})";
  const std::string point = R"({"type": "point", "position": [0, 1, 0], "intensity": 1})";
  const Scene quad = scene_from_json(scene_json(lambert(), quad_light(), kPenumbra.x0));
  const Scene quad_sky_point = scene_from_json(scene_json(lambert(), quad_light() + ", " + sky + ", " + point, kPenumbra.x0));
  const Scene quad_sphere = scene_from_json(scene_json(lambert(), quad_light() + ", " + sphere_light(), kPenumbra.x0));
  const Scene sky_only = scene_from_json(scene_json(lambert(), sky, kPenumbra.x0));
  EXPECT_EQ(wide_cv_lights(quad, Estimator::Auto), 1);
  EXPECT_EQ(wide_cv_lights(quad_sky_point, Estimator::Auto), 1);
  EXPECT_EQ(wide_cv_lights(quad_sphere, Estimator::Auto), 2);
  EXPECT_EQ(wide_cv_lights(sky_only, Estimator::Cv), 0);

  RenderOptions o = estimator_options(Estimator::Auto, 4, SamplerType::Sobol, 1);
  ASSERT_EQ(o.cv_samples, CvSamples::Auto);
  EXPECT_TRUE(adaptive_cv_samples(quad, o));
  EXPECT_TRUE(adaptive_cv_samples(quad_sky_point, o));
  EXPECT_FALSE(adaptive_cv_samples(quad_sphere, o));
  EXPECT_FALSE(adaptive_cv_samples(sky_only, o));
  EXPECT_EQ(control_variate_samples_wide(quad, o), 16);
  EXPECT_EQ(control_variate_samples_wide(quad_sphere, o), 2);
  o.cv_samples = CvSamples::Adaptive;
  EXPECT_TRUE(adaptive_cv_samples(quad_sphere, o));
  o.cv_samples = CvSamples::Fixed;
  EXPECT_FALSE(adaptive_cv_samples(quad, o));
  o.cv_samples = CvSamples::Auto;
  RenderOptions off = o;
  off.estimator = Estimator::Mis;
  EXPECT_FALSE(adaptive_cv_samples(quad, off));
  off = o;
  off.shadows = false;
  EXPECT_FALSE(adaptive_cv_samples(quad, off));
  off = o;
  off.replicates = 1;
  EXPECT_FALSE(adaptive_cv_samples(quad, off));
  off.sampler = SamplerType::Independent;
  EXPECT_TRUE(adaptive_cv_samples(quad, off));
  EXPECT_EQ(parse_cv_samples("auto"), CvSamples::Auto);
  EXPECT_EQ(to_string(CvSamples::Auto), "auto");
  EXPECT_THROW(parse_cv_samples("wide"), InputError);
}

// The rule on a film (Film::cv_wide, cv_round_limit): narrow for samples 0
// and 1; then by the snapshot at the largest power of two <= s, excluding
// the sample's own replicate.
TEST(CvAdaptiveRule, SnapshotsAtPowersOfTwoAndExcludesTheOwnReplicate) {
  Film film(1, 1, {}, 4);
  EXPECT_EQ(film.cv_round_limit(0), 2u);
  // Sample 0 (replicate 0) sees penumbra, sample 1 does not.
  film.add_sample(0, Rgb(1.0f));
  film.note_cv_sample(0, 1u);
  EXPECT_EQ(film.cv_round_limit(0), 1u);
  film.add_sample(0, Rgb(1.0f));
  film.note_cv_sample(0, 0u);
  EXPECT_EQ(film.extras(0).cv_snapshot, 1u);
  EXPECT_EQ(film.cv_round_limit(0), 2u);  // samples 2 and 3, then 4 needs the snapshot at 4
  EXPECT_EQ(film.cv_wide(0, 0), 0u);
  EXPECT_EQ(film.cv_wide(0, 1), 0u);
  EXPECT_NE(film.cv_wide(0, 2), 0u);   // replicate 2: replicate 0 saw penumbra
  EXPECT_NE(film.cv_wide(0, 3), 0u);
  // Sample 2 (replicate 2) sees penumbra: not in the snapshot until 4.
  film.add_sample(0, Rgb(1.0f));
  film.note_cv_sample(0, 1u);
  EXPECT_EQ(film.extras(0).cv_snapshot, 1u);
  EXPECT_EQ(film.extras(0).cv_seen, 5u);
  film.add_sample(0, Rgb(1.0f));
  film.note_cv_sample(0, 0u);
  EXPECT_EQ(film.extras(0).cv_snapshot, 5u);
  EXPECT_EQ(film.cv_round_limit(0), 4u);
  EXPECT_NE(film.cv_wide(0, 4), 0u);  // replicate 0: replicate 2 saw penumbra
  // A pixel where only replicate 0 saw penumbra: its own later samples stay narrow.
  Film one(1, 1, {}, 4);
  one.extras(0).cv_snapshot = 1;
  one.pixel(0).radiance.n = 8;
  EXPECT_EQ(one.cv_wide(0, 8), 0u);
  EXPECT_NE(one.cv_wide(0, 9), 0u);
  // Per light group (G = 64 / R = 8): light 1's penumbra widens lights 1,
  // 9, 17 and 25, not light 0.
  Film lights(1, 1, {}, 8);
  EXPECT_EQ(lights.cv_light_groups(), 8);
  lights.extras(0).cv_snapshot = uint64_t(1) << (1 * 8 + 0);  // light 1, replicate 0
  EXPECT_EQ(lights.cv_wide(0, 9), (1u << 1) | (1u << 9) | (1u << 17) | (1u << 25));
  EXPECT_EQ(lights.cv_wide(0, 8), 0u);  // replicate 0's own
  // R = 1 (the independent sampler): its own earlier samples count.
  Film ind(1, 1, {}, 1);
  ind.extras(0).cv_snapshot = 1;
  EXPECT_NE(ind.cv_wide(0, 2), 0u);
}

// Lit: exact (U) and never wide; shadowed: 0. Quad and sphere lights.
TEST(EstimatorCvAdaptive, LitIsExactAndShadowedIsZeroAndNeitherGoesWide) {
  for (const auto& [light, name] : {std::pair{quad_light(), "quad"}, std::pair{sphere_light(), "sphere"}}) {
    for (const Occlusion& o : {kLit, kShadowed}) {
      SCOPED_TRACE(std::string(name) + ", " + o.what);
      const Scene scene = scene_from_json(scene_json(lambert(), light, o.x0));
      const Estimate analytic = render_estimate(scene, estimator_options(Estimator::Analytic, 1));
      for (SamplerType s : {SamplerType::Sobol, SamplerType::Independent}) {
        RenderStats fixed_stats, adaptive_stats;
        const Image fixed = render(scene, adaptive_options(64, s, 2, false), {"stderr"}, &fixed_stats);
        const Image adaptive = render(scene, adaptive_options(64, s, 2), {"stderr"}, &adaptive_stats);
        const double mean = adaptive.at(0, 0, 0), se = adaptive.at(adaptive.channel("stderr.R"), 0, 0);
        EXPECT_EQ(mean, fixed.at(0, 0, 0)) << to_string(s);
        if (o.x0 == kLit.x0) {
          EXPECT_NEAR(mean, analytic.mean, 1e-6 * analytic.mean) << to_string(s);
          EXPECT_LE(se, 1e-6 * analytic.mean) << to_string(s);
        } else {
          EXPECT_EQ(mean, 0.0) << to_string(s);
          EXPECT_EQ(se, 0.0) << to_string(s);
        }
        EXPECT_EQ(adaptive_stats.shadow_rays, fixed_stats.shadow_rays) << to_string(s) << ": went wide";
      }
    }
  }
}

// Penumbra: the t-test against the quadrature, and its power to see 1%.
void check_penumbra(const std::string& json, double expected, int spp, const std::string& what) {
  SCOPED_TRACE(what);
  const Scene scene = scene_from_json(json);
  RenderStats fixed_stats, adaptive_stats;
  render(scene, adaptive_options(spp, SamplerType::Independent, 5, false), {}, &fixed_stats);
  const Image image = render(scene, adaptive_options(spp, SamplerType::Independent, 5), {"stderr"}, &adaptive_stats);
  Estimate est;
  est.n = size_t(spp);
  est.mean = image.at(0, 0, 0);
  est.stderr_ = image.at(image.channel("stderr.R"), 0, 0);
  std::printf("  %-22s mean %.7f expected %.7f rel.stderr %.2e shadow rays %.2fx fixed\n", what.c_str(), est.mean,
              expected, est.stderr_ / expected, double(adaptive_stats.shadow_rays) / double(fixed_stats.shadow_rays));
  EXPECT_GT(adaptive_stats.shadow_rays, 2 * fixed_stats.shadow_rays) << "the penumbra never went wide";
  const TTestResult t = render_t_test(est, expected, kAlpha);
  EXPECT_TRUE(t.passed) << t.report;
  EXPECT_FALSE(render_t_test(est, expected * 1.01, kAlpha).passed) << "cannot see a 1% error";
  EXPECT_FALSE(render_t_test(est, expected * 0.99, kAlpha).passed) << "cannot see a 1% error";
}

TEST(EstimatorCvAdaptive, PenumbraUnderQuadAndSphereLightsIsUnbiased) {
  check_penumbra(scene_json(lambert(), quad_light(), kPenumbra.x0),
                 rectangle_reference(lambert().f_cos, kPenumbra.x0), 100000, "quad, lambert");
  check_penumbra(scene_json(phong(), quad_light(), kPenumbra.x0), rectangle_reference(phong().f_cos, kPenumbra.x0),
                 100000, "quad, phong");
  check_penumbra(scene_json(lambert(), sphere_light(), kPenumbra.x0), sphere_reference(lambert().f_cos, kPenumbra.x0),
                 100000, "sphere, lambert");
}

// Sobol with replicates: the rule decides from other replicates only, so
// each sample stays unbiased. Over independent seeds, the mean of the pixel
// means against the quadrature, with the spread over seeds as the error.
TEST(EstimatorCvAdaptive, PenumbraUnderSobolReplicatesIsUnbiasedOverSeeds) {
  const Scene scene = scene_from_json(scene_json(lambert(), quad_light(), kPenumbra.x0));
  const double expected = rectangle_reference(lambert().f_cos, kPenumbra.x0);
  constexpr int kSeeds = 40;
  double sum = 0.0, sum2 = 0.0;
  for (int seed = 0; seed < kSeeds; ++seed) {
    const double m = render(scene, adaptive_options(1024, SamplerType::Sobol, 100 + seed), {}).at(0, 0, 0);
    sum += m;
    sum2 += m * m;
  }
  Estimate est;
  est.n = kSeeds;
  est.mean = sum / kSeeds;
  est.stderr_ = std::sqrt(std::max(0.0, (sum2 - sum * sum / kSeeds) / (kSeeds - 1)) / kSeeds);
  std::printf("  sobol R=8 over %d seeds: mean %.7f expected %.7f rel.stderr %.2e\n", kSeeds, est.mean, expected,
              est.stderr_ / expected);
  EXPECT_TRUE(render_t_test(est, expected, kAlpha).passed) << est.mean << " vs " << expected;
  EXPECT_FALSE(render_t_test(est, expected * 1.01, kAlpha).passed) << "cannot see a 1% error";
  EXPECT_FALSE(render_t_test(est, expected * 0.99, kAlpha).passed) << "cannot see a 1% error";
}

// A box casting a soft shadow under a quad light. At 4x4 pixels a round
// takes many samples of each pixel and meets the powers of two.
std::string soft_shadow(int width, int height) {
  return R"({
  "camera": {"position": [0, 2.2, 3.2], "look_at": [0, 0.3, 0], "fov_y": 25, "resolution": [)" +
         std::to_string(width) + ", " + std::to_string(height) + R"(]},
  "materials": {"floor": {"type": "lambert", "albedo": 0.75}, "box": {"type": "lambert", "albedo": 0.5}},
  "shapes": [
    {"type": "quad", "corner": [-2, 0, -2], "edge_u": [0, 0, 4], "edge_v": [4, 0, 0], "material": "floor"},
    {"type": "quad", "corner": [-0.6, 0.6, -0.3], "edge_u": [0, 0, 0.6], "edge_v": [0.6, 0, 0], "material": "box"}
  ],
  "lights": [{"type": "quad", "corner": [-0.5, 1.6, -0.5], "edge_u": [1, 0, 0], "edge_v": [0, 0, 1], "radiance": 6}]
})";
}

bool same_bits(const Film& a, const Film& b) {
  if (a.pixel_count() != b.pixel_count()) return false;
  for (size_t i = 0; i < a.pixel_count(); ++i) {
    const PixelState &p = a.pixel(i), &q = b.pixel(i);
    if (p.radiance.n != q.radiance.n || std::memcmp(&p.radiance.mean, &q.radiance.mean, sizeof(Vec3d)) != 0 ||
        std::memcmp(&p.radiance.m2, &q.radiance.m2, sizeof(Vec3d)) != 0 || a.extras(i).cv_seen != b.extras(i).cv_seen ||
        a.extras(i).cv_snapshot != b.extras(i).cv_snapshot)
      return false;
  }
  return true;
}

TEST(EstimatorCvAdaptive, SameImageForAnyThreadCount) {
  const Scene scene = scene_from_json(soft_shadow(24, 20));  // two tile columns, two rows
  RenderOptions o = adaptive_options(64, SamplerType::Sobol, 9);
  o.threads = 1;
  const Film one = render_film(scene, o, Film(24, 20, {}, 8)).film;
  for (int threads : {2, 3}) {
    o.threads = threads;
    EXPECT_TRUE(same_bits(one, render_film(scene, o, Film(24, 20, {}, 8)).film)) << threads << " threads";
  }
  size_t penumbra = 0;
  for (size_t i = 0; i < one.pixel_count(); ++i) penumbra += one.extras(i).cv_seen != 0;
  EXPECT_GT(penumbra, 0u) << "no pixel saw penumbra: the test proves nothing";
}

// Interrupted after `after` samples of a pass, written as a checkpoint image
// and read back, then finished: the same bits as one uninterrupted render;
// and the same for a render continued to more samples.
TEST(EstimatorCvAdaptive, ResumeInsideAPassIsBitExact) {
  const Scene scene = scene_from_json(soft_shadow(4, 4));
  for (SamplerType s : {SamplerType::Sobol, SamplerType::Independent}) {
    SCOPED_TRACE(to_string(s));
    RenderOptions o = adaptive_options(96, s, 4);
    o.threads = 1;
    const int R = effective_replicates(s, o.replicates);
    const Film whole = render_film(scene, o, Film(4, 4, {}, R)).film;
    for (uint64_t after : {40u, 300u, 700u}) {
      SCOPED_TRACE(after);
      std::atomic<bool> stop{false};
      RenderControl control;
      control.interrupt = &stop;
      control.progress = [&stop, after](double, uint64_t drawn) {
        if (drawn >= after) stop = true;
      };
      const RenderResult cut = render_film(scene, o, Film(4, 4, {}, R), control);
      ASSERT_EQ(cut.end, RenderEnd::Interrupted);
      const Image state = cut.film.to_image(true);
      const Film back = Film::from_image(state, {}, "checkpoint.exr", R);
      const Film finished = render_film(scene, o, back).film;
      EXPECT_TRUE(same_bits(whole, finished));
    }
    // A finished render of fewer samples continued to 96: its rounds fall
    // elsewhere (3, 4, 8, ... or 5, 8, ... or 40, 56, ... instead of 2, 4, 8,
    // ..., 32, 48, ...), its pixels the same.
    for (int spp : {3, 5, 40}) {
      SCOPED_TRACE(spp);
      RenderOptions first = o;
      first.spp = spp;
      const Image state = render_film(scene, first, Film(4, 4, {}, R)).film.to_image(true);
      EXPECT_TRUE(same_bits(whole, render_film(scene, o, Film::from_image(state, {}, "checkpoint.exr", R)).film));
    }
  }
}

// A film without the mask channels (a checkpoint from before them, or one
// where no pixel saw penumbra) reads back with no bit set.
TEST(EstimatorCvAdaptive, CheckpointWithoutMasksReadsAsNone) {
  Film film(2, 1, {}, 8);
  film.add_sample(0, Rgb(1.0f));
  Image image = film.to_image(true);
  EXPECT_LT(image.uint_channel("state.cv_seen.hi"), 0);
  film.extras(1).cv_seen = 0x8000000000000001ULL;
  film.extras(1).cv_snapshot = 1;
  image = film.to_image(true);
  ASSERT_GE(image.uint_channel("state.cv_seen.hi"), 0);
  const Film back = Film::from_image(image, {}, "k.exr", 8);
  EXPECT_EQ(back.extras(1).cv_seen, 0x8000000000000001ULL);
  EXPECT_EQ(back.extras(1).cv_snapshot, 1u);
  EXPECT_EQ(back.extras(0).cv_seen, 0u);
}

}  // namespace
}  // namespace radiant::test
