// A tile's pixel states as bytes: what one process sends another to hand it
// a tile and what comes back once the tile is rendered (radiant-mpi,
// docs/scale_out.md). A pixel's statistics depend on the order of its
// samples, so the process that renders a tile continues from the state the
// pixel has, and the film takes back the state it reached: the same bits as
// if one process had drawn every sample.
#pragma once

#include "integrators/pass_plan.h"

#include <radiant/film.h>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace radiant {

// Bytes per pixel of a film's state: the radiance statistics (mean and M2 in
// double, the count, the pass target), the adaptive control-variate masks,
// the AOV sums the film has and, with R > 1 replicates, the R replicate sums.
size_t pixel_state_bytes(const Film& film);

// Appends the states of the tile's pixels, row by row, to `out`.
void pack_tile_state(const Film& film, const TileRect& tile, std::vector<uint8_t>& out);

// Writes what pack_tile_state() wrote (for a film of the same layout) into
// the tile's pixels of `film`; returns the bytes read. Throws RenderError
// when `size` is too short for the tile.
size_t unpack_tile_state(Film& film, const TileRect& tile, const uint8_t* data, size_t size);

}  // namespace radiant
