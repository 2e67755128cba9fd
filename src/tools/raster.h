// A minimal RGB canvas for the pictures radiant draws itself (the heatmap's
// colour bar, the lobe plot's PNG): filled rectangles, antialiased-free
// lines and a 3x5 pixel font for numbers and short labels. Colours are
// sRGB-encoded in [0, 1]; to_image() converts them to the linear values that
// write_image() encodes back, so a PNG shows exactly the colours drawn.
#pragma once

#include <radiant/film.h>
#include <radiant/math.h>

#include <string>
#include <vector>

namespace radiant {

class Canvas {
 public:
  Canvas(int width, int height, Rgb background);
  int width() const { return m_width; }
  int height() const { return m_height; }
  void set(int x, int y, Rgb srgb);
  void fill_rect(int x0, int y0, int x1, int y1, Rgb srgb);  // [x0, x1) x [y0, y1)
  void line(float x0, float y0, float x1, float y1, Rgb srgb, int thickness = 1);
  // Text in the 3x5 font scaled by `scale` (digits, '.', '-', '+', 'e', ' ',
  // and the letters a-z as crude capitals); (x, y) is the top-left corner.
  void text(int x, int y, const std::string& s, Rgb srgb, int scale = 2);
  static int text_width(const std::string& s, int scale = 2) { return int(s.size()) * 4 * scale; }
  Image to_image() const;

 private:
  int m_width, m_height;
  std::vector<Rgb> m_pixels;
};

// sRGB-encoded value to linear.
float srgb_to_linear(float v);

// A perceptually ordered colour ramp for t in [0, 1] (dark blue - purple -
// orange - pale yellow), sRGB-encoded.
Rgb heat_colour(float t);

// "%.3g"-style short label for a number.
std::string short_number(double v);

}  // namespace radiant
