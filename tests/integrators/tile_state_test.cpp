// A tile's pixel states survive the trip to another process bit for bit
// (integrators/tile_state.h): radiance statistics, counts, pass targets,
// AOV sums and replicate sums, and only the tile's pixels are touched.
#include <gtest/gtest.h>

#include <radiant/error.h>

#include "integrators/tile_state.h"

#include <cstring>
#include <random>

namespace radiant {
namespace {

// A film whose every pixel holds a different state.
Film scrambled_film(int replicates, uint32_t seed) {
  Film film(9, 7, {"albedo", "normal", "depth", "stderr"}, replicates);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 2.0f);
  for (size_t i = 0; i < film.pixel_count(); ++i) {
    const int n = 1 + int(rng() % 9);
    for (int k = 0; k < n; ++k) film.add_sample(i, Rgb(u(rng), u(rng), u(rng)));
    PixelState& p = film.pixel(i);
    PixelExtras& e = film.extras(i);
    e.albedo = Vec3d(u(rng), u(rng), u(rng));
    e.normal = Vec3d(u(rng), u(rng), u(rng));
    e.depth = u(rng);
    e.cv_seen = rng();
    e.cv_snapshot = rng();
    p.pass_target = p.radiance.n + uint32_t(rng() % 5);
  }
  return film;
}

bool same_state(const Film& a, const Film& b, size_t i) {
  const PixelState &p = a.pixel(i), &q = b.pixel(i);
  const PixelExtras &e = a.extras(i), &f = b.extras(i);
  bool same = std::memcmp(&p.radiance.mean, &q.radiance.mean, sizeof p.radiance.mean) == 0 &&
              std::memcmp(&p.radiance.m2, &q.radiance.m2, sizeof p.radiance.m2) == 0 &&
              p.radiance.n == q.radiance.n && p.pass_target == q.pass_target && e.albedo == f.albedo &&
              e.normal == f.normal && e.depth == f.depth && e.cv_seen == f.cv_seen && e.cv_snapshot == f.cv_snapshot;
  for (int r = 0; a.replicates() > 1 && r < a.replicates(); ++r) same = same && a.replicate_sum(i, r) == b.replicate_sum(i, r);
  return same;
}

TEST(TileState, ATilesStatesRoundTripBitForBitAndTouchNothingElse) {
  for (int replicates : {1, 4}) {
    const Film source = scrambled_film(replicates, 7);
    Film target = scrambled_film(replicates, 99);
    const Film before = target;
    const TileRect tile{2, 1, 7, 5};
    std::vector<uint8_t> bytes;
    pack_tile_state(source, tile, bytes);
    ASSERT_EQ(bytes.size(), size_t(5 * 4) * pixel_state_bytes(source));
    EXPECT_EQ(unpack_tile_state(target, tile, bytes.data(), bytes.size()), bytes.size());
    for (int y = 0; y < source.height(); ++y)
      for (int x = 0; x < source.width(); ++x) {
        const size_t i = size_t(y) * source.width() + x;
        const bool inside = x >= tile.x0 && x < tile.x1 && y >= tile.y0 && y < tile.y1;
        EXPECT_TRUE(same_state(inside ? source : before, target, i)) << x << "," << y << " R=" << replicates;
      }
  }
}

TEST(TileState, AShortMessageIsARenderError) {
  Film film(4, 4, {}, 1);
  std::vector<uint8_t> bytes;
  pack_tile_state(film, {0, 0, 4, 4}, bytes);
  EXPECT_THROW(unpack_tile_state(film, {0, 0, 4, 4}, bytes.data(), bytes.size() - 1), RenderError);
}

TEST(TileState, BytesPerPixelFollowTheFilmsLayout) {
  // 56: mean, M2, count, target; 16: the adaptive control-variate masks.
  EXPECT_EQ(pixel_state_bytes(Film(2, 2, {}, 1)), 72u);
  EXPECT_EQ(pixel_state_bytes(Film(2, 2, {}, 8)), 72u + 8u * 24u);
  EXPECT_EQ(pixel_state_bytes(Film(2, 2, {"albedo", "normal", "depth"}, 1)), 72u + 24u + 24u + 8u);
}

}  // namespace
}  // namespace radiant
