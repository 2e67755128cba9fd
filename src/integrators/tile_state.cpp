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

// Every field of pixel i's state that travels, in order: f(field) for each
// (the one list that packing, unpacking and the size share).
template <typename FilmT, typename F>
void for_each_field(FilmT& film, const Layout& l, size_t i, F&& f) {
  auto& p = film.pixel(i);
  auto& e = film.extras(i);
  f(p.radiance.mean);
  f(p.radiance.m2);
  f(p.radiance.n);
  f(p.pass_target);
  f(e.cv_seen);
  f(e.cv_snapshot);
  if (l.albedo) f(e.albedo);
  if (l.normal) f(e.normal);
  if (l.depth) f(e.depth);
  for (int r = 0; l.replicates > 1 && r < l.replicates; ++r) f(film.replicate_sum(i, r));
}

size_t bytes_of(const Film& film, const Layout& l) {
  size_t n = 0;
  if (film.pixel_count() > 0) for_each_field(film, l, 0, [&n](const auto& v) { n += sizeof(v); });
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

size_t pixel_state_bytes(const Film& film) { return bytes_of(film, layout_of(film)); }

void pack_tile_state(const Film& film, const TileRect& tile, std::vector<uint8_t>& out) {
  const Layout l = layout_of(film);
  const size_t start = out.size();
  out.resize(start + size_t(tile.x1 - tile.x0) * size_t(tile.y1 - tile.y0) * bytes_of(film, l));
  uint8_t* at = out.data() + start;
  for (int y = tile.y0; y < tile.y1; ++y)
    for (int x = tile.x0; x < tile.x1; ++x) {
      const size_t i = size_t(y) * film.width() + x;
      for_each_field(film, l, i, [&at](const auto& v) { put(at, v); });
    }
}

size_t unpack_tile_state(Film& film, const TileRect& tile, const uint8_t* data, size_t size) {
  const Layout l = layout_of(film);
  const size_t need = size_t(tile.x1 - tile.x0) * size_t(tile.y1 - tile.y0) * bytes_of(film, l);
  if (size < need)
    throw RenderError("a tile's state has " + std::to_string(size) + " bytes, its " +
                      std::to_string(tile.x1 - tile.x0) + "x" + std::to_string(tile.y1 - tile.y0) + " pixels need " +
                      std::to_string(need));
  const uint8_t* at = data;
  for (int y = tile.y0; y < tile.y1; ++y)
    for (int x = tile.x0; x < tile.x1; ++x) {
      const size_t i = size_t(y) * film.width() + x;
      for_each_field(film, l, i, [&at](auto& v) { get(at, v); });
    }
  return need;
}

}  // namespace radiant
