#include <radiant/error.h>
#include <radiant/shard.h>

#include <algorithm>
#include <numeric>

namespace radiant {

namespace {

// The bits of v spread to the even positions (Morton code's half).
uint64_t spread_bits(uint32_t v) {
  uint64_t x = v;
  x = (x | (x << 16)) & 0x0000ffff0000ffffull;
  x = (x | (x << 8)) & 0x00ff00ff00ff00ffull;
  x = (x | (x << 4)) & 0x0f0f0f0f0f0f0f0full;
  x = (x | (x << 2)) & 0x3333333333333333ull;
  x = (x | (x << 1)) & 0x5555555555555555ull;
  return x;
}

}  // namespace

Shard parse_shard(const std::string& text, const std::string& what) {
  const size_t slash = text.find('/');
  const auto number = [](const std::string& s, long long& out) {
    if (s.empty() || s.size() > 9 || s.find_first_not_of("0123456789") != std::string::npos) return false;
    out = std::stoll(s);
    return true;
  };
  long long k = 0, n = 0;
  if (slash == std::string::npos || !number(text.substr(0, slash), k) || !number(text.substr(slash + 1), n) ||
      n < 1 || n > kMaxShards || k >= n)
    throw InputError(what + ": expected K/N with 0 <= K < N <= " + std::to_string(kMaxShards) + ", got '" + text + "'");
  return {int(k), int(n)};
}

std::string to_string(const Shard& shard) { return std::to_string(shard.index) + "/" + std::to_string(shard.count); }

int shard_tiles_x(int width) { return (width + kShardTileSize - 1) / kShardTileSize; }
int shard_tiles_y(int height) { return (height + kShardTileSize - 1) / kShardTileSize; }

std::vector<int> tile_shards(int width, int height, int count) {
  const int tx = shard_tiles_x(width), ty = shard_tiles_y(height);
  const size_t tiles = size_t(tx) * size_t(ty);
  std::vector<uint64_t> code(tiles);
  for (size_t t = 0; t < tiles; ++t)
    code[t] = spread_bits(uint32_t(t % size_t(tx))) | (spread_bits(uint32_t(t / size_t(tx))) << 1);
  // The tiles in Z-order (codes are distinct), dealt out round-robin.
  std::vector<size_t> order(tiles);
  std::iota(order.begin(), order.end(), size_t(0));
  std::sort(order.begin(), order.end(), [&code](size_t a, size_t b) { return code[a] < code[b]; });
  std::vector<int> shard(tiles);
  for (size_t p = 0; p < tiles; ++p) shard[order[p]] = int(p % size_t(std::max(1, count)));
  return shard;
}

std::vector<uint8_t> shard_pixel_mask(int width, int height, const Shard& shard) {
  const std::vector<int> owner = tile_shards(width, height, shard.count);
  const int tx = shard_tiles_x(width);
  std::vector<uint8_t> mask(size_t(width) * size_t(height));
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      mask[size_t(y) * width + x] =
          owner[size_t(y / kShardTileSize) * tx + size_t(x / kShardTileSize)] == shard.index;
  return mask;
}

}  // namespace radiant
