// Shards: a render cut into N deterministic parts that separate processes
// render (`radiant render --shard K/N`) and `radiant merge` puts back
// together (docs/shards.md). A shard holds whole 16x16 tiles of the image;
// tile t (row-major, tiles_x columns) is numbered by its place p in the
// Z-order (Morton) curve over (tx, ty), and belongs to shard p mod N. N
// consecutive tiles of the curve lie close together, so every shard gets
// one of each small neighbourhood: a similar mix of easy and hard tiles,
// and tile counts that differ by at most one.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace radiant {

// The side of a shard's tiles in pixels (the pass planner's largest tile).
inline constexpr int kShardTileSize = 16;
// The interleave's name in a shard's header (radiant:shard_interleave).
inline constexpr const char* kShardInterleave = "zorder16";
inline constexpr int kMaxShards = 1 << 20;

// Shard `index` of `count`; {0, 1} is the whole image.
struct Shard {
  int index = 0, count = 1;
  bool whole() const { return count == 1; }
  bool operator==(const Shard&) const = default;
};

// "K/N" with 0 <= K < N <= kMaxShards. Throws InputError naming `what`.
Shard parse_shard(const std::string& text, const std::string& what);
std::string to_string(const Shard& shard);

// The tiles of a width x height image.
int shard_tiles_x(int width);
int shard_tiles_y(int height);
// For every tile (row-major), the shard of `count` it belongs to.
std::vector<int> tile_shards(int width, int height, int count);
// Per pixel (row-major), 1 where the shard holds it.
std::vector<uint8_t> shard_pixel_mask(int width, int height, const Shard& shard);

}  // namespace radiant
