// The pass planner: pure functions of the film that say which pixels get how
// many samples in the next pass, and which tiles hold them. A pass never
// changes a pixel's samples, only how many it has when the pass ends
// (docs/long_renders.md).
#pragma once

#include <radiant/film.h>
#include <radiant/integrator.h>
#include <radiant/render.h>

#include <vector>

namespace radiant {

// Sets every pixel's pass_target for the next pass; false when the render is
// complete.
bool plan_next_pass(Film& film, const RenderOptions& options, const RenderControl& control);
// True when nothing can look at the film before the render ends: no time
// limit, error target, checkpoint timer, interrupt flag or executor (a
// progress callback sees only counts). plan_next_pass then plans one pass.
bool film_unobserved(const RenderControl& control);

// Whether some pixel is below its pass_target.
bool pass_pending(const Film& film);

// A rectangle of pixels [x0, x1) x [y0, y1).
struct TileRect {
  int x0, y0, x1, y1;
};

// The tiles of a pass that hold a pending pixel. Tiles are 16x16 pixels; a
// pass with few pending tiles (late adaptive passes) is cut into smaller
// ones, down to 4x4, so that every one of `workers` has work. The tile size
// never changes a pixel's samples, only how rays are batched.
struct PassTiles {
  int width = 0, height = 0;
  int tile_size = 16, tiles_x = 0;
  std::vector<int> tiles;  // tile numbers, row-major over tiles_x columns

  TileRect rect(size_t k) const;
};
PassTiles pass_tiles(const Film& film, int workers);

}  // namespace radiant
