#include "tools/raster.h"

#include <array>
#include <cstdio>

namespace radiant {

namespace {

// 3x5 glyphs, one row per entry, bit 2 = left column.
struct Glyph {
  char c;
  std::array<uint8_t, 5> rows;
};
constexpr Glyph kGlyphs[] = {
    {'0', {7, 5, 5, 5, 7}}, {'1', {2, 6, 2, 2, 7}}, {'2', {7, 1, 7, 4, 7}}, {'3', {7, 1, 7, 1, 7}},
    {'4', {5, 5, 7, 1, 1}}, {'5', {7, 4, 7, 1, 7}}, {'6', {7, 4, 7, 5, 7}}, {'7', {7, 1, 1, 1, 1}},
    {'8', {7, 5, 7, 5, 7}}, {'9', {7, 5, 7, 1, 7}}, {'.', {0, 0, 0, 0, 2}}, {'-', {0, 0, 7, 0, 0}},
    {'+', {0, 2, 7, 2, 0}}, {'e', {7, 4, 6, 4, 7}}, {' ', {0, 0, 0, 0, 0}}, {'=', {0, 7, 0, 7, 0}},
    {'a', {2, 5, 7, 5, 5}}, {'b', {6, 5, 6, 5, 6}}, {'c', {7, 4, 4, 4, 7}}, {'d', {6, 5, 5, 5, 6}},
    {'f', {7, 4, 6, 4, 4}}, {'g', {7, 4, 5, 5, 7}}, {'h', {5, 5, 7, 5, 5}}, {'i', {7, 2, 2, 2, 7}},
    {'j', {1, 1, 1, 5, 7}}, {'k', {5, 5, 6, 5, 5}}, {'l', {4, 4, 4, 4, 7}}, {'m', {5, 7, 7, 5, 5}},
    {'n', {6, 5, 5, 5, 5}}, {'o', {7, 5, 5, 5, 7}}, {'p', {7, 5, 7, 4, 4}}, {'q', {7, 5, 5, 7, 1}},
    {'r', {6, 5, 6, 5, 5}}, {'s', {7, 4, 7, 1, 7}}, {'t', {7, 2, 2, 2, 2}}, {'u', {5, 5, 5, 5, 7}},
    {'v', {5, 5, 5, 5, 2}}, {'w', {5, 5, 7, 7, 5}}, {'x', {5, 5, 2, 5, 5}}, {'y', {5, 5, 2, 2, 2}},
    {'z', {7, 1, 2, 4, 7}}, {':', {0, 2, 0, 2, 0}}, {'/', {1, 1, 2, 4, 4}}, {'%', {5, 1, 2, 4, 5}},
};

const Glyph* find_glyph(char c) {
  if (c >= 'A' && c <= 'Z') c = char(c - 'A' + 'a');
  if (c == 'E') c = 'e';
  for (const Glyph& g : kGlyphs)
    if (g.c == c) return &g;
  return nullptr;
}

}  // namespace

Canvas::Canvas(int width, int height, Rgb background)
    : m_width(width), m_height(height), m_pixels(size_t(width) * height, background) {}

void Canvas::set(int x, int y, Rgb srgb) {
  if (x < 0 || y < 0 || x >= m_width || y >= m_height) return;
  m_pixels[size_t(y) * m_width + x] = srgb;
}

void Canvas::fill_rect(int x0, int y0, int x1, int y1, Rgb srgb) {
  for (int y = std::max(0, y0); y < std::min(y1, m_height); ++y)
    for (int x = std::max(0, x0); x < std::min(x1, m_width); ++x) m_pixels[size_t(y) * m_width + x] = srgb;
}

void Canvas::line(float x0, float y0, float x1, float y1, Rgb srgb, int thickness) {
  const float len = std::max(std::abs(x1 - x0), std::abs(y1 - y0));
  const int steps = std::max(1, int(std::ceil(len * 2.0f)));
  const int r0 = -(thickness - 1) / 2, r1 = thickness / 2;
  for (int i = 0; i <= steps; ++i) {
    const float t = float(i) / float(steps);
    const int x = int(std::lround(x0 + t * (x1 - x0))), y = int(std::lround(y0 + t * (y1 - y0)));
    for (int dy = r0; dy <= r1; ++dy)
      for (int dx = r0; dx <= r1; ++dx) set(x + dx, y + dy, srgb);
  }
}

void Canvas::text(int x, int y, const std::string& s, Rgb srgb, int scale) {
  for (size_t i = 0; i < s.size(); ++i) {
    const Glyph* g = find_glyph(s[i]);
    if (!g) continue;
    const int gx = x + int(i) * 4 * scale;
    for (int row = 0; row < 5; ++row)
      for (int col = 0; col < 3; ++col)
        if (g->rows[row] & (4 >> col)) fill_rect(gx + col * scale, y + row * scale, gx + (col + 1) * scale, y + (row + 1) * scale, srgb);
  }
}

Image Canvas::to_image() const {
  Image image(m_width, m_height, {"R", "G", "B"});
  for (size_t i = 0; i < m_pixels.size(); ++i)
    for (int c = 0; c < 3; ++c) image.planes[c][i] = srgb_to_linear(m_pixels[i][c]);
  return image;
}

float srgb_to_linear(float v) {
  v = std::clamp(v, 0.0f, 1.0f);
  return v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f);
}

Rgb heat_colour(float t) {
  // Five hand-picked stops, interpolated linearly in sRGB.
  static constexpr std::array<Rgb, 5> stops = {Rgb(0.02f, 0.02f, 0.12f), Rgb(0.22f, 0.10f, 0.55f),
                                               Rgb(0.70f, 0.18f, 0.50f), Rgb(0.98f, 0.55f, 0.12f),
                                               Rgb(1.00f, 0.98f, 0.70f)};
  if (!std::isfinite(t)) return Rgb(0.0f, 1.0f, 0.0f);  // non-finite error: green
  t = std::clamp(t, 0.0f, 1.0f) * float(stops.size() - 1);
  const int i = std::min(int(t), int(stops.size()) - 2);
  const float f = t - float(i);
  return stops[i] * (1.0f - f) + stops[i + 1] * f;
}

std::string short_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

}  // namespace radiant
