// The image being rendered: per pixel the mean of its samples, the standard
// error of that mean (from a running variance), and optional AOVs.
#pragma once

#include <radiant/math.h>

#include <map>
#include <string>
#include <vector>

namespace radiant {

// Welford's running mean and variance of one pixel's samples, in double.
struct PixelStats {
  Vec3d mean{0.0};
  Vec3d m2{0.0};
  uint32_t n = 0;
  void add(Rgb x) {
    ++n;
    const Vec3d d = Vec3d(x) - mean;
    mean += d / double(n);
    m2 += d * (Vec3d(x) - mean);
  }
  // Standard error of the mean: sqrt(sample variance / n).
  Vec3d standard_error() const {
    if (n < 2) return Vec3d(0.0);
    return glm::sqrt(m2 / (double(n) * double(n - 1)));
  }
};

// A float image with named channels ("R", "G", "B", "stderr.R", ...), stored
// channel after channel, plus string metadata for the file header.
struct Image {
  int width = 0, height = 0;
  std::vector<std::string> channels;
  std::vector<std::vector<float>> planes;  // one per channel, row-major, top row first
  std::map<std::string, std::string> metadata;

  Image() = default;
  Image(int w, int h, std::vector<std::string> names);
  int channel(const std::string& name) const;  // -1 when absent
  float& at(int c, int x, int y) { return planes[c][size_t(y) * width + x]; }
  float at(int c, int x, int y) const { return planes[c][size_t(y) * width + x]; }
  Rgb rgb(int x, int y) const;
};

}  // namespace radiant
