// The image being rendered. A Film holds, per pixel, the running statistics of
// its samples (Welford's mean and sum of squared deviations, in double, and
// the count) and the sums of the AOVs. Every pixel carries its own sample
// count, so a render can stop anywhere (a time limit, a signal, adaptive
// sampling) and continue later from exactly the same state: the state is
// saved into the EXR as exact 32-bit unsigned channels (docs/long_renders.md).
#pragma once

#include <radiant/math.h>

#include <cstdint>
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
  // luminance(standard error) / luminance(mean); negative when the mean's
  // luminance is at most 1e-6 (black pixels have no relative error).
  double relative_error() const;
};

// A float image with named channels ("R", "G", "B", "stderr.R", ...), stored
// channel after channel, plus string metadata for the file header. Exact
// 32-bit unsigned channels (a Film's state) are kept apart from the float ones.
struct Image {
  int width = 0, height = 0;
  std::vector<std::string> channels;
  std::vector<std::vector<float>> planes;  // one per channel, row-major, top row first
  std::vector<std::string> uint_channels;
  std::vector<std::vector<uint32_t>> uint_planes;
  std::map<std::string, std::string> metadata;

  Image() = default;
  Image(int w, int h, std::vector<std::string> names);
  int channel(const std::string& name) const;  // -1 when absent
  int uint_channel(const std::string& name) const;  // -1 when absent
  float& at(int c, int x, int y) { return planes[c][size_t(y) * width + x]; }
  float at(int c, int x, int y) const { return planes[c][size_t(y) * width + x]; }
  Rgb rgb(int x, int y) const;
};

// What a render accumulates per pixel.
struct PixelState {
  PixelStats radiance;
  Vec3d albedo{0.0}, normal{0.0};  // sums over the samples
  double depth = 0.0;              // sum over the samples
  // The count the current pass brings this pixel to (saved with the state,
  // so that a resumed render finishes the pass the checkpoint interrupted).
  uint32_t pass_target = 0;
};

class Film {
 public:
  // `aovs` as parse_aov_list() returns them ("albedo", "normal", "depth", "stderr").
  Film(int width, int height, std::vector<std::string> aovs);

  int width() const { return m_width; }
  int height() const { return m_height; }
  const std::vector<std::string>& aovs() const { return m_aovs; }
  bool has_aov(const std::string& name) const;
  PixelState& pixel(int x, int y) { return m_pixels[size_t(y) * m_width + x]; }
  const PixelState& pixel(int x, int y) const { return m_pixels[size_t(y) * m_width + x]; }
  PixelState& pixel(size_t i) { return m_pixels[i]; }
  const PixelState& pixel(size_t i) const { return m_pixels[i]; }
  size_t pixel_count() const { return m_pixels.size(); }

  // Mean of the pixels' relative errors over the pixels that have one (the
  // stopping rule of --target-error), 0 when none has.
  double mean_relative_error() const;
  uint64_t total_samples() const;
  uint32_t min_samples() const;
  uint32_t max_samples() const;

  // The image: R, G, B (each pixel's mean) and the requested AOVs (means of
  // the AOV samples, stderr the standard error of the mean); with
  // `with_state`, also the exact state channels that from_image() reads.
  Image to_image(bool with_state) const;
  // Rebuilds a film from an image written with its state. Throws InputError
  // naming `file` and the channel when the state is missing or inconsistent.
  static Film from_image(const Image& image, const std::vector<std::string>& aovs, const std::string& file);

 private:
  int m_width, m_height;
  std::vector<std::string> m_aovs;
  std::vector<PixelState> m_pixels;
};

}  // namespace radiant
