#include "integrators/pass_plan.h"

#include <algorithm>
#include <cmath>

namespace radiant {

namespace {

constexpr int kTileSize = 16, kSmallestTile = 4;

bool tile_pending(const Film& film, const TileRect& r) {
  for (int y = r.y0; y < r.y1; ++y)
    for (int x = r.x0; x < r.x1; ++x)
      if (film.pixel(x, y).radiance.n < film.pixel(x, y).pass_target) return true;
  return false;
}

// The factor by which a standard error estimated with nu degrees of freedom
// is raised to an upper confidence bound of the true one: sqrt(nu /
// chi2_q(nu)), with the chi-square quantile by Wilson and Hilferty's (1931)
// cube-root normal approximation, q the normal quantile z's probability.
double upper_bound_factor(double nu, double z) {
  const double c = 2.0 / (9.0 * nu);
  const double cube = std::max(1.0 - c + z * std::sqrt(c), 0.2);
  return std::sqrt(1.0 / (cube * cube * cube));
}

// Adaptive sampling (RenderControl::target_error): targets are whole rounds
// of the replicates (R samples, one per replicate), so that every stopping
// decision sees balanced ones.
bool plan_adaptive_pass(Film& film, const RenderOptions& options, const RenderControl& control) {
  const uint32_t cap = static_cast<uint32_t>(options.spp);
  const size_t count = film.pixel_count();
  const uint32_t R = static_cast<uint32_t>(film.replicates());
  const auto round = [cap, R](uint64_t n) {
    return static_cast<uint32_t>(std::min<uint64_t>(cap, (n + R - 1) / R * R));
  };
  const uint32_t first = round(static_cast<uint32_t>(std::max(1, control.min_spp)));
  if (film.min_samples() < first) {
    for (size_t i = 0; i < count; ++i) {
      if (!film.holds(i)) continue;
      PixelState& p = film.pixel(i);
      p.pass_target = std::max(p.radiance.n, first);
    }
    return true;
  }
  // Each pixel's error as an upper confidence bound (the 76% one-sided
  // bound, z = -0.7; chi-square with the estimate's degrees of freedom:
  // R - 1 with replicates, n - 1 without; a factor of 1.29 for R = 8), both
  // for its own stop and in the image's mean. A pixel stops when its error estimate happens to be low; with 7
  // degrees of freedom (R = 8) the pixels that stopped on the plain estimate
  // were those whose error was underestimated, and the achieved mean error
  // was 1.3-1.6x the target. The bound was chosen by measurement
  // (tests/integrators/target_error_achieved_test.cpp, docs/long_renders.md):
  // z = 0 left 1.2-1.4x, z = -1 0.75-0.98x, z = -1.5 0.65-0.9x.
  constexpr double z = -0.7;
  const auto bound = [&](size_t i) {
    const double nu = R > 1 ? double(R - 1) : double(film.pixel(i).radiance.n) - 1.0;
    return film.relative_error(i) * upper_bound_factor(nu, z);
  };
  double sum = 0.0;
  size_t known = 0;
  for (size_t i = 0; i < count; ++i) {
    const double e = film.relative_error(i);
    if (e < 0.0) continue;
    sum += bound(i);
    ++known;
  }
  if (known == 0 || sum <= control.target_error * double(known)) return false;
  bool any = false;
  for (size_t i = 0; i < count; ++i) {
    if (!film.holds(i)) continue;
    PixelState& p = film.pixel(i);
    const uint32_t n = p.radiance.n;
    p.pass_target = n;
    // A pixel whose error is unknown (fewer than 2 samples) is never done.
    if (n >= cap || bound(i) <= control.target_error) continue;
    const uint32_t more = std::max({first, n / 4, 1u});
    p.pass_target = std::max(n + 1, round(uint64_t(n) + more));
    any = true;
  }
  return any;
}

}  // namespace

// Without adaptive sampling the passes bring every pixel to 1, 2, 4, ... 64
// samples, then by 64 a pass up to 256 and by a quarter beyond (a step of
// max(64, n / 4)), so that the image is even wherever a time limit, a signal
// or a checkpoint finds it. The levels come from the held pixels only (a
// shard's, Film::hold_only), and only they are planned. A render that
// nothing can look at before it ends (film_unobserved) takes one pass to
// the cap: each pixel still draws its samples in order, so its bits are
// the same, in fewer rounds of four samples a pixel.
bool plan_next_pass(Film& film, const RenderOptions& options, const RenderControl& control) {
  if (control.target_error > 0.0) return plan_adaptive_pass(film, options, control);
  const uint32_t cap = static_cast<uint32_t>(options.spp);
  const Film::SampleRange range = film.sample_range();
  const uint32_t reached = range.max;
  const uint32_t step = std::max(1u, std::min(reached, std::max(64u, reached / 4)));
  // Pixels a stopped pass left behind first catch up with the others.
  const uint64_t next = range.min < reached ? uint64_t(reached) : uint64_t(reached) + step;
  const uint32_t level = film_unobserved(control) ? cap : static_cast<uint32_t>(std::min<uint64_t>(cap, next));
  bool any = false;
  for (size_t i = 0; i < film.pixel_count(); ++i) {
    if (!film.holds(i)) continue;
    PixelState& p = film.pixel(i);
    p.pass_target = std::max(p.radiance.n, level);
    any = any || p.radiance.n < p.pass_target;
  }
  return any;
}

bool film_unobserved(const RenderControl& control) {
  return control.time_limit_seconds <= 0.0 && control.target_error <= 0.0 && control.checkpoint_seconds <= 0.0 &&
         !control.interrupt && !control.executor;
}

bool pass_pending(const Film& film) {
  for (size_t i = 0; i < film.pixel_count(); ++i)
    if (film.pixel(i).radiance.n < film.pixel(i).pass_target) return true;
  return false;
}

TileRect PassTiles::rect(size_t k) const {
  const int t = tiles[k];
  const int x0 = (t % tiles_x) * tile_size, y0 = (t / tiles_x) * tile_size;
  return {x0, y0, std::min(x0 + tile_size, width), std::min(y0 + tile_size, height)};
}

PassTiles pass_tiles(const Film& film, int workers) {
  PassTiles pass;
  pass.width = film.width();
  pass.height = film.height();
  for (pass.tile_size = kTileSize;; pass.tile_size /= 2) {
    pass.tiles.clear();
    pass.tiles_x = (pass.width + pass.tile_size - 1) / pass.tile_size;
    const int tiles_y = (pass.height + pass.tile_size - 1) / pass.tile_size;
    for (int t = 0; t < pass.tiles_x * tiles_y; ++t) {
      pass.tiles.push_back(t);
      if (!tile_pending(film, pass.rect(pass.tiles.size() - 1))) pass.tiles.pop_back();
    }
    if (pass.tile_size == kSmallestTile || pass.tiles.size() >= size_t(4 * workers)) break;
  }
  return pass;
}

}  // namespace radiant
