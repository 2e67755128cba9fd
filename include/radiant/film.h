// The image being rendered. A Film holds, per pixel, the running statistics of
// its samples (Welford's mean and sum of squared deviations, in double, and
// the count), the sums of the AOVs and, with R > 1 replicates (sampler.h),
// the sum of each replicate's samples, from which the standard error is
// computed (docs/estimators.md). Every pixel carries its own sample
// count, so a render can stop anywhere (a time limit, a signal, adaptive
// sampling) and continue later from exactly the same state: the state is
// saved into the EXR as exact 32-bit unsigned channels (docs/long_renders.md).
#pragma once

#include <radiant/large_buffer.h>
#include <radiant/math.h>

#include <algorithm>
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

// What a render accumulates per pixel and touches for every sample: one
// 64-byte cache line (the film's arrays start on a line, large_buffer.h), so
// that a pass's sweeps of the film and each tile's rounds read and write
// one line per pixel, not the two or three a 136-byte record straddles.
struct alignas(64) PixelState {
  PixelStats radiance;
  // The count the current pass brings this pixel to (saved with the state,
  // so that a resumed render finishes the pass the checkpoint interrupted).
  uint32_t pass_target = 0;
};
static_assert(sizeof(PixelState) == 64);

// The rest of a pixel's state, kept apart from PixelState: only a render
// with AOVs or adaptive control-variate samples touches it.
struct PixelExtras {
  Vec3d albedo{0.0}, normal{0.0};  // sums over the samples
  double depth = 0.0;              // sum over the samples
  // Adaptive control-variate samples (Film::cv_wide): bit g R + r is set
  // once a sample of replicate r saw penumbra from a light of group g (light
  // k is in group k mod G, G = Film::cv_light_groups()); the snapshot is its
  // value when the count last reached a power of two.
  uint64_t cv_seen = 0;
  uint64_t cv_snapshot = 0;
};

// The AOVs a Film can add (SPEC.md --aov) from a comma-separated list:
// "albedo", "normal", "depth", "stderr", each once, in the order given.
// Throws InputError naming --aov for any other name.
std::vector<std::string> parse_aov_list(const std::string& list);

class Film {
 public:
  // `aovs` as parse_aov_list() returns them ("albedo", "normal", "depth",
  // "stderr"); `replicates` as effective_replicates() gives it for the
  // sampler (1: the samples are taken as independent).
  Film(int width, int height, std::vector<std::string> aovs, int replicates = 1);

  int width() const { return m_width; }
  int height() const { return m_height; }
  const std::vector<std::string>& aovs() const { return m_aovs; }
  bool has_aov(const std::string& name) const;
  PixelState& pixel(int x, int y) { return m_pixels[size_t(y) * m_width + x]; }
  const PixelState& pixel(int x, int y) const { return m_pixels[size_t(y) * m_width + x]; }
  PixelState& pixel(size_t i) { return m_pixels[i]; }
  const PixelState& pixel(size_t i) const { return m_pixels[i]; }
  PixelExtras& extras(size_t i) { return m_extras[i]; }
  const PixelExtras& extras(size_t i) const { return m_extras[i]; }
  size_t pixel_count() const { return m_pixels.size(); }
  int replicates() const { return m_replicates; }

  // The pixels this film holds: a shard's tiles (radiant/shard.h, 1 per
  // held pixel), every pixel until set. The summaries below (sample counts,
  // errors) look at the held pixels only, and the pass planner plans no
  // other pixel.
  void hold_only(std::vector<uint8_t> mask);
  bool holds(size_t i) const { return m_held.empty() || m_held[i]; }
  size_t held_count() const;
  // Pixel i's whole state (statistics, AOV sums, replicate sums) copied from
  // `other`, a film of the same size and replicates (radiant merge).
  void copy_pixel(const Film& other, size_t i);

  // Adds the pixel's next sample (number pixel(i).radiance.n, so of
  // replicate n % R) to pixel i. A sample that is not finite is counted as 0
  // and never written: the answer is false then. Inline: the tile renderer
  // calls it once per sample.
  bool add_sample(size_t i, Rgb value) {
    const bool finite = is_finite(value);
    if (!finite) value = Rgb(0.0f);
    PixelStats& s = m_pixels[i].radiance;
    if (m_replicates > 1) m_replicate_sums[i * m_replicates + s.n % uint32_t(m_replicates)] += Vec3d(value);
    s.add(value);
    return finite;
  }
  // Adaptive control-variate samples (docs/estimators.md). Lights are
  // named by bit k mod 32 of a light mask. After add_sample, note_cv_sample
  // notes the lights whose penumbra that sample saw, and snapshots what the
  // pixel has seen when its count reaches a power of two. cv_wide: the
  // lights for which sample s (s <= the pixel's count, not crossing the
  // next power of two past it: cv_round_limit) takes the wide n: none for
  // s < 2; else those whose group, in the snapshot at the largest power of
  // two <= s, has a replicate other than s's own (with R = 1, the
  // independent sampler: any) that saw penumbra. A function of the samples
  // before that power of two alone, however the rounds fell.
  void note_cv_sample(size_t i, uint32_t penumbra_lights);
  uint32_t cv_wide(size_t i, uint32_t s) const;
  // The light groups the 64 mask bits hold for R replicates: 64 / R (at
  // least 1); lights k and k + G share one.
  int cv_light_groups() const { return std::max(1, 64 / m_replicates); }
  // How many samples a round may take from pixel i, from its count n on, so
  // that none of them needs a snapshot not taken yet.
  uint32_t cv_round_limit(size_t i) const;
  // The sum of replicate r's samples of pixel i (R > 1 only).
  const Vec3d& replicate_sum(size_t i, int r) const { return m_replicate_sums[i * m_replicates + r]; }
  // Written only to restore a pixel's state (a checkpoint, a tile that
  // another process rendered: integrators/tile_state.h).
  Vec3d& replicate_sum(size_t i, int r) { return m_replicate_sums[i * m_replicates + r]; }

  // The standard error of pixel i's mean. R = 1: sqrt(sample variance / n).
  // R > 1: with c_r the samples and m_r the mean of replicate r, w_r = c_r / n,
  // k the replicates that have a sample and m the pixel's mean,
  //   stderr^2 = k / (k - 1) * sum_r w_r^2 (m_r - m)^2,
  // which is the spread of the replicate means over sqrt(k) when every
  // replicate has the same count. Unknown (+infinity) with fewer than 2
  // samples: an error is never claimed to be 0 from one sample.
  Vec3d standard_error(size_t i) const;
  bool error_known(size_t i) const { return m_pixels[i].radiance.n >= 2; }
  // luminance(standard error) / luminance(mean); +infinity when the error is
  // unknown; negative when the mean's luminance is at most 1e-6 (black
  // pixels have no relative error).
  double relative_error(size_t i) const;
  // Mean of the held pixels' relative errors over the pixels that have one (the
  // stopping rule of --target-error); +infinity when any pixel's error is
  // unknown, 0 when every pixel is black.
  double mean_relative_error() const;
  uint64_t total_samples() const { return sample_range().total; }
  uint32_t min_samples() const { return sample_range().min; }
  uint32_t max_samples() const { return sample_range().max; }
  // The fewest and most samples of a held pixel and their total, in one
  // sweep of the film (0, 0 and 0 when it holds none).
  struct SampleRange {
    uint32_t min, max;
    uint64_t total;
  };
  SampleRange sample_range() const;

  // The image: R, G, B (each pixel's mean) and the requested AOVs (means of
  // the AOV samples, stderr the standard error of the mean, -1 where it is
  // unknown); with `with_state`, also the exact state channels that
  // from_image() reads.
  Image to_image(bool with_state) const;
  // Rebuilds a film of `replicates` replicates from an image written with
  // its state. Throws InputError naming `file` and the channel when the
  // state is missing or inconsistent.
  static Film from_image(const Image& image, const std::vector<std::string>& aovs, const std::string& file,
                         int replicates = 1);

 private:
  int m_width, m_height;
  std::vector<std::string> m_aovs;
  int m_replicates;
  // (Huge-page blocks, zeroed by the kernel and first touched by the render
  // or not at all: radiant/large_buffer.h. Sized once, in the constructor.)
  std::vector<PixelState, ZeroedBufferAllocator<PixelState>> m_pixels;
  std::vector<PixelExtras, ZeroedBufferAllocator<PixelExtras>> m_extras;  // beside m_pixels, index for index
  std::vector<Vec3d, ZeroedBufferAllocator<Vec3d>> m_replicate_sums;  // pixel i's replicate r at i * R + r (R > 1 only)
  std::vector<uint8_t> m_held;          // empty: every pixel
};

}  // namespace radiant
