#include "integrators/tile_state.h"

#include <radiant/error.h>

#include <cstring>
#include <string>

namespace radiant {

namespace {

struct Layout {
  bool albedo, normal, depth;
  int replicates;
};

Layout layout_of(const Film& film) {
  return {film.has_aov("albedo"), film.has_aov("normal"), film.has_aov("depth"), film.replicates()};
}

size_t bytes_of(const Layout& l) {
  const size_t vec = 3 * sizeof(double);
  size_t n = 2 * vec + 2 * sizeof(uint32_t);
  if (l.albedo) n += vec;
  if (l.normal) n += vec;
  if (l.depth) n += sizeof(double);
  if (l.replicates > 1) n += size_t(l.replicates) * vec;
  return n;
}

// The bytes of one value, copied as they are: every rank runs the same
// build on the same kind of machine (docs/scale_out.md).
template <typename T>
void put(uint8_t*& at, const T& v) {
  std::memcpy(at, &v, sizeof(T));
  at += sizeof(T);
}
template <typename T>
void get(const uint8_t*& at, T& v) {
  std::memcpy(&v, at, sizeof(T));
  at += sizeof(T);
}

}  // namespace

size_t pixel_state_bytes(const Film& film) { return bytes_of(layout_of(film)); }

void pack_tile_state(const Film& film, const TileRect& tile, std::vector<uint8_t>& out) {
  const Layout l = layout_of(film);
  const size_t start = out.size();
  out.resize(start + size_t(tile.x1 - tile.x0) * size_t(tile.y1 - tile.y0) * bytes_of(l));
  uint8_t* at = out.data() + start;
  for (int y = tile.y0; y < tile.y1; ++y)
    for (int x = tile.x0; x < tile.x1; ++x) {
      const size_t i = size_t(y) * film.width() + x;
      const PixelState& p = film.pixel(i);
      put(at, p.radiance.mean);
      put(at, p.radiance.m2);
      put(at, p.radiance.n);
      put(at, p.pass_target);
      if (l.albedo) put(at, p.albedo);
      if (l.normal) put(at, p.normal);
      if (l.depth) put(at, p.depth);
      for (int r = 0; l.replicates > 1 && r < l.replicates; ++r) put(at, film.replicate_sum(i, r));
    }
}

size_t unpack_tile_state(Film& film, const TileRect& tile, const uint8_t* data, size_t size) {
  const Layout l = layout_of(film);
  const size_t need = size_t(tile.x1 - tile.x0) * size_t(tile.y1 - tile.y0) * bytes_of(l);
  if (size < need)
    throw RenderError("a tile's state has " + std::to_string(size) + " bytes, its " +
                      std::to_string(tile.x1 - tile.x0) + "x" + std::to_string(tile.y1 - tile.y0) + " pixels need " +
                      std::to_string(need));
  const uint8_t* at = data;
  for (int y = tile.y0; y < tile.y1; ++y)
    for (int x = tile.x0; x < tile.x1; ++x) {
      const size_t i = size_t(y) * film.width() + x;
      PixelState& p = film.pixel(i);
      get(at, p.radiance.mean);
      get(at, p.radiance.m2);
      get(at, p.radiance.n);
      get(at, p.pass_target);
      if (l.albedo) get(at, p.albedo);
      if (l.normal) get(at, p.normal);
      if (l.depth) get(at, p.depth);
      for (int r = 0; l.replicates > 1 && r < l.replicates; ++r) get(at, film.replicate_sum(i, r));
    }
  return need;
}

}  // namespace radiant
