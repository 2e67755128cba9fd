#include "integrators/pass_plan.h"

#include <algorithm>

namespace radiant {

namespace {

constexpr int kTileSize = 16, kSmallestTile = 4;

bool tile_pending(const Film& film, const TileRect& r) {
  for (int y = r.y0; y < r.y1; ++y)
    for (int x = r.x0; x < r.x1; ++x)
      if (film.pixel(x, y).radiance.n < film.pixel(x, y).pass_target) return true;
  return false;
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
  if (film.mean_relative_error() <= control.target_error) return false;
  bool any = false;
  for (size_t i = 0; i < count; ++i) {
    if (!film.holds(i)) continue;
    PixelState& p = film.pixel(i);
    const uint32_t n = p.radiance.n;
    p.pass_target = n;
    // A pixel whose error is unknown (fewer than 2 samples) is never done.
    if (n >= cap || film.relative_error(i) <= control.target_error) continue;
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
// shard's, Film::hold_only), and only they are planned.
bool plan_next_pass(Film& film, const RenderOptions& options, const RenderControl& control) {
  if (control.target_error > 0.0) return plan_adaptive_pass(film, options, control);
  const uint32_t cap = static_cast<uint32_t>(options.spp);
  const uint32_t reached = film.max_samples();
  const uint32_t step = std::max(1u, std::min(reached, std::max(64u, reached / 4)));
  // Pixels a stopped pass left behind first catch up with the others.
  const uint64_t next = film.min_samples() < reached ? uint64_t(reached) : uint64_t(reached) + step;
  const uint32_t level = static_cast<uint32_t>(std::min<uint64_t>(cap, next));
  bool any = false;
  for (size_t i = 0; i < film.pixel_count(); ++i) {
    if (!film.holds(i)) continue;
    PixelState& p = film.pixel(i);
    p.pass_target = std::max(p.radiance.n, level);
    any = any || p.radiance.n < p.pass_target;
  }
  return any;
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
