// Progressive rendering (render.h): every pixel draws its samples in index
// order from its own count, so pausing for checkpoints, stopping on an
// interrupt or a time limit and continuing, or saving the film into an EXR
// and reading it back, give exactly the pixels of one uninterrupted render.
// Adaptive sampling meets its target, is deterministic and stays unbiased.
#include <radiant/error.h>
#include <radiant/image_io.h>
#include <radiant/render.h>

#include "app/binary_runner.h"
#include "support/scene_support.h"
#include "support/stats.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>

namespace radiant::test {
namespace {

// A small room: a quad light, a Lambert floor, a glossy sphere and a
// shadow, so that pixels differ in value and in variance.
constexpr const char* kRoom = R"({
  "camera": {"position": [0, 1, 3], "look_at": [0, 0.6, 0], "fov_y": 50, "resolution": [24, 20]},
  "materials": {"white": {"type": "lambert", "albedo": 0.7},
                "gloss": {"type": "phong", "diffuse": 0.2, "specular": 0.5, "exponent": 60}},
  "shapes": [{"type": "quad", "corner": [-2, 0, -2], "edge_u": [0, 0, 4], "edge_v": [4, 0, 0], "material": "white"},
             {"type": "sphere", "center": [0.3, 0.5, 0], "radius": 0.45, "material": "gloss"}],
  "lights": [{"type": "quad", "corner": [-0.4, 2, -0.4], "edge_u": [0.8, 0, 0], "edge_v": [0, 0, 0.8], "radiance": 6}]
})";

RenderOptions room_options(int spp) {
  RenderOptions o;
  o.spp = spp;
  o.sampler = SamplerType::Sobol;
  o.seed = 3;
  return o;
}

const std::vector<std::string> kAllAovs = {"albedo", "normal", "depth", "stderr"};

void expect_same_state(const Film& a, const Film& b) {
  ASSERT_EQ(a.pixel_count(), b.pixel_count());
  for (size_t i = 0; i < a.pixel_count(); ++i) {
    const PixelState &p = a.pixel(i), &q = b.pixel(i);
    const PixelExtras &e = a.extras(i), &f = b.extras(i);
    ASSERT_EQ(p.radiance.n, q.radiance.n) << "pixel " << i;
    for (int c = 0; c < 3; ++c) {
      // Bit for bit, not approximately.
      ASSERT_EQ(std::bit_cast<uint64_t>(p.radiance.mean[c]), std::bit_cast<uint64_t>(q.radiance.mean[c])) << i;
      ASSERT_EQ(std::bit_cast<uint64_t>(p.radiance.m2[c]), std::bit_cast<uint64_t>(q.radiance.m2[c])) << i;
      ASSERT_EQ(e.albedo[c], f.albedo[c]) << i;
      ASSERT_EQ(e.normal[c], f.normal[c]) << i;
    }
    ASSERT_EQ(e.depth, f.depth) << i;
    ASSERT_EQ(e.cv_seen, f.cv_seen) << i;
    ASSERT_EQ(e.cv_snapshot, f.cv_snapshot) << i;
  }
  ASSERT_EQ(a.replicates(), b.replicates());
  if (a.replicates() > 1)
    for (size_t i = 0; i < a.pixel_count(); ++i)
      for (int r = 0; r < a.replicates(); ++r)
        for (int c = 0; c < 3; ++c)
          ASSERT_EQ(std::bit_cast<uint64_t>(a.replicate_sum(i, r)[c]), std::bit_cast<uint64_t>(b.replicate_sum(i, r)[c]))
              << "pixel " << i << " replicate " << r;
}

// A film for a render with these options (its replicates).
Film fresh_film(const Scene& scene, const RenderOptions& options, const std::vector<std::string>& aovs = kAllAovs) {
  return Film(scene.camera.width(), scene.camera.height(), aovs, effective_replicates(options.sampler, options.replicates));
}

TEST(Progressive, PausesInterruptsAndTimeLimitsContinueToTheSamePixels) {
  const Scene scene = scene_from_json(kRoom);
  // Sobol with its default 8 replicates; stratified with 5 (24 = 4 x 5 + 4:
  // replicates of 5 and 4 samples, their strata fixed by the cap).
  for (int variant = 0; variant < 2; ++variant) {
  SCOPED_TRACE(variant ? "stratified, 5 replicates" : "sobol, 8 replicates");
  RenderOptions options = room_options(24);
  if (variant) {
    options.sampler = SamplerType::Stratified;
    options.replicates = 5;
  }
  const RenderResult once = render_film(scene, options, fresh_film(scene, options));
  ASSERT_EQ(once.end, RenderEnd::Complete);
  ASSERT_EQ(once.film.min_samples(), 24u);
  ASSERT_EQ(once.film.max_samples(), 24u);

  // A checkpoint before every sample pass of every tile.
  {
    RenderControl control;
    int checkpoints = 0;
    control.checkpoint_seconds = 1e-9;
    control.checkpoint = [&](const Film& f) {
      ++checkpoints;
      EXPECT_LT(f.total_samples(), once.film.total_samples());
    };
    const RenderResult paused = render_film(scene, options, fresh_film(scene, options), control);
    EXPECT_EQ(paused.end, RenderEnd::Complete);
    EXPECT_GT(checkpoints, 10);
    expect_same_state(once.film, paused.film);
  }
  // Interrupted after the first tile, then continued (with another thread count).
  {
    std::atomic<bool> stop{false};
    RenderControl control;
    control.interrupt = &stop;
    control.progress = [&stop](double, uint64_t) { stop = true; };
    RenderResult part = render_film(scene, options, fresh_film(scene, options), control);
    EXPECT_EQ(part.end, RenderEnd::Interrupted);
    EXPECT_GT(part.film.total_samples(), 0u);
    EXPECT_LT(part.film.total_samples(), once.film.total_samples());
    RenderOptions one_thread = options;
    one_thread.threads = 1;
    const RenderResult rest = render_film(scene, one_thread, std::move(part.film));
    EXPECT_EQ(rest.end, RenderEnd::Complete);
    expect_same_state(once.film, rest.film);
  }
  // Stopped by a time limit, then continued.
  {
    RenderControl control;
    control.time_limit_seconds = 1e-3;
    RenderResult part = render_film(scene, options, fresh_film(scene, options), control);
    EXPECT_EQ(part.end, RenderEnd::TimeLimit);
    EXPECT_LT(part.film.total_samples(), once.film.total_samples());
    const RenderResult rest = render_film(scene, options, std::move(part.film));
    expect_same_state(once.film, rest.film);
  }
  // 12 spp, then continued to 24 (sobol: the stratified strata are fixed by the cap).
  if (!variant) {
    RenderResult part = render_film(scene, room_options(12), fresh_film(scene, room_options(12)));
    EXPECT_EQ(part.film.max_samples(), 12u);
    const RenderResult rest = render_film(scene, options, std::move(part.film));
    expect_same_state(once.film, rest.film);
  }
  }
}

TEST(Progressive, ATimeLimitLeavesAnEvenImage) {
  const Scene scene = scene_from_json(kRoom);
  RenderControl control;
  control.time_limit_seconds = 0.05;
  const RenderResult r = render_film(scene, room_options(1 << 24), fresh_film(scene, room_options(1), {}), control);
  EXPECT_EQ(r.end, RenderEnd::TimeLimit);
  ASSERT_GE(r.film.min_samples(), 1u);
  // Passes grow by at most a quarter past 64 samples (doubling before).
  EXPECT_LE(r.film.max_samples(), std::max(2 * r.film.min_samples(), r.film.min_samples() + r.film.min_samples() / 4 + 64));
  EXPECT_GE(r.stats.seconds, 0.05);
}

TEST(Progressive, TheFilmRoundTripsThroughTheExrExactly) {
  const Scene scene = scene_from_json(kRoom);
  RenderControl control;
  control.time_limit_seconds = 2e-3;  // uneven counts and pending pass targets
  const RenderResult r = render_film(scene, room_options(64), fresh_film(scene, room_options(64)), control);
  ScratchDir dir;
  const std::string path = (dir / "state.exr").string();
  write_image(r.film.to_image(true), path);
  const Image back = read_image(path);
  EXPECT_EQ(back.channel("R"), 0);
  EXPECT_LT(back.channel("state.n"), 0) << "the state is kept apart from the float channels";
  const Film film = Film::from_image(back, kAllAovs, path, r.film.replicates());
  expect_same_state(r.film, film);
  for (size_t i = 0; i < film.pixel_count(); ++i) ASSERT_EQ(film.pixel(i).pass_target, r.film.pixel(i).pass_target);

  // A damaged state is bad input naming the file and the channel.
  Image broken = back;
  const int hi = broken.uint_channel("state.m2.G.hi");
  ASSERT_GE(hi, 0);
  broken.uint_planes[hi][5] = 0xbff00000u;  // -1 (with .lo 0): a negative sum of squares
  broken.uint_planes[broken.uint_channel("state.m2.G.lo")][5] = 0u;
  try {
    Film::from_image(broken, kAllAovs, path, r.film.replicates());
    ADD_FAILURE() << "accepted a negative m2";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ": channel state.m2.G: invalid value at pixel (5, 0)"), std::string::npos)
        << e.what();
  }
  broken = back;
  broken.uint_planes[broken.uint_channel("state.mean.B.hi")][0] = 0x7ff80000u;  // NaN
  EXPECT_THROW(Film::from_image(broken, kAllAovs, path, r.film.replicates()), InputError);
  broken = back;
  const int lo = broken.uint_channel("state.depth.Z.lo");
  broken.uint_channels.erase(broken.uint_channels.begin() + lo);
  broken.uint_planes.erase(broken.uint_planes.begin() + lo);
  EXPECT_THROW(Film::from_image(broken, kAllAovs, path, r.film.replicates()), InputError);
  // The replicates' sums are part of the state (sobol, 8 replicates).
  ASSERT_EQ(r.film.replicates(), 8);
  broken = back;
  const int rep = broken.uint_channel("state.replicate7.G.hi");
  ASSERT_GE(rep, 0);
  broken.uint_channels.erase(broken.uint_channels.begin() + rep);
  broken.uint_planes.erase(broken.uint_planes.begin() + rep);
  EXPECT_THROW(Film::from_image(broken, kAllAovs, path, 8), InputError);
  // A film with fewer AOVs than the checkpoint reads its part of the state.
  EXPECT_EQ(Film::from_image(back, {}, path, r.film.replicates()).total_samples(), r.film.total_samples());
}

// A Lambert plane in a white furnace, every pixel rho * L, rendered with
// uniform hemisphere sampling so that every pixel has variance.
constexpr const char* kFurnace = R"({
  "camera": {"type": "orthographic", "position": [0, 3, 0.01], "look_at": [0, 0, 0], "height": 1, "resolution": [16, 16]},
  "materials": {"m": {"type": "lambert", "albedo": 0.6}},
  "shapes": [{"type": "quad", "corner": [-1, 0, -1], "edge_u": [0, 0, 2], "edge_v": [2, 0, 0], "material": "m"}],
  "lights": [{"type": "environment", "radiance": 1.5}]
})";

TEST(Progressive, AdaptiveSamplingMeetsItsTargetUnbiasedAndDeterministic) {
  const Scene scene = scene_from_json(kFurnace);
  RenderOptions options = room_options(1 << 16);
  options.estimator = Estimator::Uniform;
  options.sampler = SamplerType::Independent;
  RenderControl control;
  control.target_error = 0.02;
  control.min_spp = 16;
  const RenderResult r = render_film(scene, options, fresh_film(scene, options, {}), control);
  EXPECT_EQ(r.end, RenderEnd::Complete);
  EXPECT_LE(r.film.mean_relative_error(), control.target_error);
  EXPECT_GT(r.film.mean_relative_error(), 0.5 * control.target_error) << "stopped far later than needed";
  EXPECT_EQ(r.film.min_samples() >= 16u, true);
  EXPECT_GT(r.film.max_samples(), r.film.min_samples()) << "every pixel got the same count";
  // No pixel is left above the target without having been given more
  // samples: those still at the first pass's count were at or below it.
  for (size_t i = 0; i < r.film.pixel_count(); ++i) {
    const PixelState& p = r.film.pixel(i);
    if (p.radiance.n == 16u) EXPECT_LE(r.film.relative_error(i), control.target_error) << "pixel " << i;
  }
  // The image agrees with rho L (a t-test on the mean of the pixels, with
  // their standard errors).
  double sum = 0.0, var = 0.0;
  for (size_t i = 0; i < r.film.pixel_count(); ++i) {
    const PixelState& p = r.film.pixel(i);
    sum += p.radiance.mean[1];
    var += std::pow(r.film.standard_error(i)[1], 2);
  }
  const double n = double(r.film.pixel_count());
  const Estimate e{sum / n, std::sqrt(var) / n, r.film.total_samples()};
  EXPECT_TRUE(t_test(e, 0.6 * 1.5).passed) << t_test(e, 0.6 * 1.5).report;
  EXPECT_FALSE(t_test(e, 0.6 * 1.5 * 1.01).passed) << "the test cannot tell 1% off";
  // The same pixels with one thread.
  RenderOptions one = options;
  one.threads = 1;
  const RenderResult r1 = render_film(scene, one, fresh_film(scene, one, {}), control);
  expect_same_state(r.film, r1.film);
}

TEST(Progressive, AdaptiveSamplingSpendsSamplesWhereTheErrorIs) {
  // In the room, the pixels in the light's penumbra and on the glossy sphere
  // are noisier than the lit floor: at equal total samples, the adaptive
  // image's mean relative error is below the uniform one's.
  const Scene scene = scene_from_json(kRoom);
  RenderOptions options = room_options(1 << 16);
  options.sampler = SamplerType::Independent;
  RenderControl control;
  control.target_error = 0.02;
  const RenderResult adaptive = render_film(scene, options, fresh_film(scene, options, {}), control);
  ASSERT_EQ(adaptive.end, RenderEnd::Complete);
  const uint64_t per_pixel = adaptive.film.total_samples() / adaptive.film.pixel_count();
  RenderOptions fixed = room_options(int(per_pixel));
  fixed.sampler = SamplerType::Independent;
  const RenderResult uniform = render_film(scene, fixed, fresh_film(scene, fixed, {}));
  EXPECT_LT(adaptive.film.mean_relative_error(), uniform.film.mean_relative_error())
      << per_pixel << " spp on average; adaptive " << adaptive.film.mean_relative_error() << ", uniform "
      << uniform.film.mean_relative_error();
}

}  // namespace
}  // namespace radiant::test
