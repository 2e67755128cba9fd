#include <radiant/error.h>
#include <radiant/film.h>
#include <radiant/sampler.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <functional>
#include <limits>
#include <span>

namespace radiant {

Image::Image(int w, int h, std::vector<std::string> names) : width(w), height(h), channels(std::move(names)) {
  planes.assign(channels.size(), std::vector<float>(size_t(w) * h, 0.0f));
}

int Image::channel(const std::string& name) const {
  for (size_t i = 0; i < channels.size(); ++i)
    if (channels[i] == name) return static_cast<int>(i);
  return -1;
}

int Image::uint_channel(const std::string& name) const {
  for (size_t i = 0; i < uint_channels.size(); ++i)
    if (uint_channels[i] == name) return static_cast<int>(i);
  return -1;
}

Rgb Image::rgb(int x, int y) const {
  const int r = channel("R"), g = channel("G"), b = channel("B");
  return {r >= 0 ? at(r, x, y) : 0.0f, g >= 0 ? at(g, x, y) : 0.0f, b >= 0 ? at(b, x, y) : 0.0f};
}

Film::Film(int width, int height, std::vector<std::string> aovs, int replicates)
    : m_width(width),
      m_height(height),
      m_aovs(std::move(aovs)),
      m_replicates(std::max(1, replicates)),
      m_pixels(size_t(width) * height),
      m_extras(m_pixels.size()),
      m_replicate_sums(m_replicates > 1 ? m_pixels.size() * size_t(m_replicates) : 0) {
}

Vec3d Film::standard_error(size_t i) const {
  const PixelStats& s = m_pixels[i].radiance;
  if (!error_known(i)) return Vec3d(std::numeric_limits<double>::infinity());
  if (m_replicates == 1) return glm::sqrt(s.m2 / (double(s.n) * double(s.n - 1)));
  // Randomised QMC: the replicate means' spread about the pixel's mean,
  // each weighted by its share of the samples.
  const uint32_t R = static_cast<uint32_t>(m_replicates);
  const uint32_t k = std::min(s.n, R);
  Vec3d total(0.0);
  for (uint32_t r = 0; r < k; ++r) total += replicate_sum(i, int(r));
  const Vec3d mean = total / double(s.n);
  Vec3d sum2(0.0);
  for (uint32_t r = 0; r < k; ++r) {
    const double c = replicate_samples(s.n, r, R);
    const Vec3d d = replicate_sum(i, int(r)) / c - mean;
    sum2 += (c * c) * d * d;
  }
  return glm::sqrt(sum2 * (double(k) / (double(k - 1) * double(s.n) * double(s.n))));
}

double Film::relative_error(size_t i) const {
  if (!error_known(i)) return std::numeric_limits<double>::infinity();
  const double mean_lum = luminance(Rgb(m_pixels[i].radiance.mean));
  if (!(mean_lum > 1e-6)) return -1.0;
  return luminance(Rgb(standard_error(i))) / mean_lum;
}

bool Film::has_aov(const std::string& name) const {
  return std::find(m_aovs.begin(), m_aovs.end(), name) != m_aovs.end();
}

void Film::hold_only(std::vector<uint8_t> mask) {
  if (mask.size() != m_pixels.size())
    throw RenderError("film: a mask of " + std::to_string(mask.size()) + " pixels for " +
                      std::to_string(m_pixels.size()));
  m_held = std::move(mask);
}

size_t Film::held_count() const {
  return m_held.empty() ? m_pixels.size() : size_t(std::count(m_held.begin(), m_held.end(), uint8_t(1)));
}

void Film::copy_pixel(const Film& other, size_t i) {
  m_pixels[i] = other.m_pixels[i];
  m_extras[i] = other.m_extras[i];
  for (int r = 0; r < m_replicates && m_replicates > 1; ++r)
    m_replicate_sums[i * m_replicates + r] = other.m_replicate_sums[i * m_replicates + r];
}

void Film::note_cv_sample(size_t i, uint32_t penumbra_lights) {
  PixelExtras& p = m_extras[i];
  const uint32_t n = m_pixels[i].radiance.n;  // the sample was number n - 1
  const uint32_t R = uint32_t(m_replicates), G = uint32_t(cv_light_groups()), r = (n - 1) % R;
  for (uint32_t b = 0; b < 32; ++b)
    if (penumbra_lights & (1u << b)) p.cv_seen |= uint64_t(1) << ((b % G) * R + r);
  if (std::has_single_bit(n)) p.cv_snapshot = p.cv_seen;
}

uint32_t Film::cv_wide(size_t i, uint32_t s) const {
  const uint64_t snapshot = m_extras[i].cv_snapshot;
  if (s < 2 || snapshot == 0) return 0;
  const uint32_t R = uint32_t(m_replicates), G = uint32_t(cv_light_groups()), r = s % R;
  const uint64_t replicates = R >= 64 ? ~uint64_t(0) : (uint64_t(1) << R) - 1;
  const uint64_t others = R > 1 ? replicates & ~(uint64_t(1) << r) : replicates;
  uint32_t wide = 0;
  for (uint32_t b = 0; b < 32; ++b)
    if ((snapshot >> ((b % G) * R)) & others) wide |= 1u << b;
  return wide;
}

uint32_t Film::cv_round_limit(size_t i) const {
  const uint32_t n = m_pixels[i].radiance.n;
  if (n < 2) return 2 - n;                      // samples 0 and 1: no snapshot needed
  if (n >= (1u << 31)) return UINT32_MAX - n;   // past the last power of two
  return 2 * std::bit_floor(n) - n;             // up to the next power of two
}

double Film::mean_relative_error() const {
  double sum = 0.0;
  size_t n = 0;
  for (size_t i = 0; i < m_pixels.size(); ++i) {
    if (!holds(i)) continue;
    if (!error_known(i)) return std::numeric_limits<double>::infinity();
    const double r = relative_error(i);
    if (r >= 0.0) {
      sum += r;
      ++n;
    }
  }
  return n ? sum / double(n) : 0.0;
}

Film::SampleRange Film::sample_range() const {
  uint32_t lo = UINT32_MAX, hi = 0;
  uint64_t total = 0;
  for (size_t i = 0; i < m_pixels.size(); ++i)
    if (holds(i)) {
      const uint32_t n = m_pixels[i].radiance.n;
      lo = std::min(lo, n);
      hi = std::max(hi, n);
      total += n;
    }
  return {lo == UINT32_MAX ? 0 : lo, hi, total};
}

namespace {

// The doubles of a pixel's state, named as their EXR channels (each saved as
// "<name>.hi" and "<name>.lo", the two halves of its bit pattern).
using Field = std::function<double&(PixelState&, PixelExtras&)>;
std::vector<std::pair<std::string, Field>> state_fields(const Film& film) {
  std::vector<std::pair<std::string, Field>> f;
  const char* rgb[3] = {"R", "G", "B"};
  const char* xyz[3] = {"X", "Y", "Z"};
  for (int c = 0; c < 3; ++c)
    f.emplace_back(std::string("state.mean.") + rgb[c], [c](PixelState& p, PixelExtras&) -> double& { return p.radiance.mean[c]; });
  for (int c = 0; c < 3; ++c)
    f.emplace_back(std::string("state.m2.") + rgb[c], [c](PixelState& p, PixelExtras&) -> double& { return p.radiance.m2[c]; });
  if (film.has_aov("albedo"))
    for (int c = 0; c < 3; ++c)
      f.emplace_back(std::string("state.albedo.") + rgb[c], [c](PixelState&, PixelExtras& e) -> double& { return e.albedo[c]; });
  if (film.has_aov("normal"))
    for (int c = 0; c < 3; ++c)
      f.emplace_back(std::string("state.normal.") + xyz[c], [c](PixelState&, PixelExtras& e) -> double& { return e.normal[c]; });
  if (film.has_aov("depth")) f.emplace_back("state.depth.Z", [](PixelState&, PixelExtras& e) -> double& { return e.depth; });
  return f;
}

// The name of replicate r's sum of channel c ("state.replicate3.G").
std::string replicate_channel(int r, int c) {
  const char* rgb[3] = {"R", "G", "B"};
  return "state.replicate" + std::to_string(r) + "." + rgb[c];
}

// A 64-bit value per pixel as two exact UINT planes "<name>.hi", "<name>.lo".
void put_u64_plane(Image& image, const std::string& name, size_t count, const std::function<uint64_t(size_t)>& value) {
  std::vector<uint32_t> hi(count), lo(count);
  for (size_t i = 0; i < count; ++i) {
    const uint64_t bits = value(i);
    hi[i] = static_cast<uint32_t>(bits >> 32);
    lo[i] = static_cast<uint32_t>(bits);
  }
  image.uint_channels.push_back(name + ".hi");
  image.uint_planes.push_back(std::move(hi));
  image.uint_channels.push_back(name + ".lo");
  image.uint_planes.push_back(std::move(lo));
}

// Pixel i's value of the planes put_u64_plane wrote (channel indices hi, lo).
uint64_t u64_at(const Image& image, int hi, int lo, size_t i) {
  return (uint64_t(image.uint_planes[hi][i]) << 32) | image.uint_planes[lo][i];
}

void put_double_plane(Image& image, const std::string& name, size_t count, const std::function<double(size_t)>& value) {
  put_u64_plane(image, name, count, [&value](size_t i) { return std::bit_cast<uint64_t>(value(i)); });
}

// Reads the plane `name` written by put_double_plane, calling set(i, v) for
// every pixel; throws naming the file and the channel where it is missing or
// a value is not finite (or negative, with `non_negative`).
void get_double_plane(const Image& image, const std::string& name, const std::string& file, bool non_negative,
                      const std::function<void(size_t, double)>& set) {
  const int hi = image.uint_channel(name + ".hi"), lo = image.uint_channel(name + ".lo");
  if (hi < 0 || lo < 0) throw InputError(file + ": channel " + name + ": missing from the checkpoint");
  const size_t count = size_t(image.width) * image.height;
  for (size_t i = 0; i < count; ++i) {
    const double v = std::bit_cast<double>(u64_at(image, hi, lo, i));
    if (!std::isfinite(v) || (non_negative && v < 0.0))
      throw InputError(file + ": channel " + name + ": invalid value at pixel (" + std::to_string(i % image.width) +
                       ", " + std::to_string(i / image.width) + ")");
    set(i, v);
  }
}

// The adaptive control-variate masks (PixelExtras::cv_seen, cv_snapshot), as
// "<name>.hi" and "<name>.lo"; written only when some pixel has a bit set,
// and read as 0 where absent (a film without them has none set).
using MaskField = uint64_t PixelExtras::*;
constexpr std::pair<const char*, MaskField> kMaskFields[] = {{"state.cv_seen", &PixelExtras::cv_seen},
                                                             {"state.cv_snapshot", &PixelExtras::cv_snapshot}};

void put_mask_planes(Image& image, std::span<const PixelExtras> pixels) {
  const bool any = std::any_of(pixels.begin(), pixels.end(), [](const PixelExtras& p) { return p.cv_seen != 0; });
  if (!any) return;
  for (const auto& field : kMaskFields)
    put_u64_plane(image, field.first, pixels.size(), [&pixels, &field](size_t i) { return pixels[i].*field.second; });
}

void get_mask_planes(const Image& image, const std::string& file, std::span<PixelExtras> pixels) {
  for (const auto& field : kMaskFields) {
    const std::string name = field.first;
    const int hi = image.uint_channel(name + ".hi"), lo = image.uint_channel(name + ".lo");
    if (hi < 0 && lo < 0) continue;
    if (hi < 0 || lo < 0) throw InputError(file + ": channel " + name + ": half of it is missing from the checkpoint");
    for (size_t i = 0; i < pixels.size(); ++i)
      pixels[i].*field.second = u64_at(image, hi, lo, i);
  }
}

constexpr const char* kCountChannel = "state.n";
constexpr const char* kTargetChannel = "state.target";

}  // namespace

Image Film::to_image(bool with_state) const {
  std::vector<std::string> names = {"R", "G", "B"};
  if (has_aov("albedo")) names.insert(names.end(), {"albedo.R", "albedo.G", "albedo.B"});
  if (has_aov("normal")) names.insert(names.end(), {"normal.X", "normal.Y", "normal.Z"});
  if (has_aov("depth")) names.push_back("depth.Z");
  if (has_aov("stderr")) names.insert(names.end(), {"stderr.R", "stderr.G", "stderr.B"});
  Image image(m_width, m_height, names);
  const int c_albedo = image.channel("albedo.R"), c_normal = image.channel("normal.X"),
            c_depth = image.channel("depth.Z"), c_stderr = image.channel("stderr.R");
  for (size_t i = 0; i < m_pixels.size(); ++i) {
    const PixelState& p = m_pixels[i];
    const PixelExtras& e = m_extras[i];
    for (int c = 0; c < 3; ++c) image.planes[c][i] = static_cast<float>(p.radiance.mean[c]);
    if (c_stderr >= 0) {
      const Vec3d se = error_known(i) ? standard_error(i) : Vec3d(-1.0);
      for (int c = 0; c < 3; ++c) image.planes[c_stderr + c][i] = static_cast<float>(se[c]);
    }
    const double inv = p.radiance.n ? 1.0 / p.radiance.n : 0.0;
    if (c_albedo >= 0)
      for (int c = 0; c < 3; ++c) image.planes[c_albedo + c][i] = static_cast<float>(e.albedo[c] * inv);
    if (c_normal >= 0)
      for (int c = 0; c < 3; ++c) image.planes[c_normal + c][i] = static_cast<float>(e.normal[c] * inv);
    if (c_depth >= 0) image.planes[c_depth][i] = static_cast<float>(e.depth * inv);
  }
  if (with_state) {
    const size_t count = m_pixels.size();
    image.uint_channels.push_back(kCountChannel);
    image.uint_planes.emplace_back(count);
    for (size_t i = 0; i < count; ++i) image.uint_planes.back()[i] = m_pixels[i].radiance.n;
    image.uint_channels.push_back(kTargetChannel);
    image.uint_planes.emplace_back(count);
    for (size_t i = 0; i < count; ++i) image.uint_planes.back()[i] = m_pixels[i].pass_target;
    // (Named fields, not a structured binding: clang 14 cannot capture one.)
    for (const auto& state : state_fields(*this)) {
      const auto& field = state.second;
      put_double_plane(image, state.first, count, [this, &field](size_t i) {
        PixelState p = m_pixels[i];
        PixelExtras e = m_extras[i];
        return field(p, e);
      });
    }
    put_mask_planes(image, m_extras);
    if (m_replicates > 1)
      for (int r = 0; r < m_replicates; ++r)
        for (int c = 0; c < 3; ++c)
          put_double_plane(image, replicate_channel(r, c), count,
                           [this, r, c](size_t i) { return replicate_sum(i, r)[c]; });
  }
  return image;
}

Film Film::from_image(const Image& image, const std::vector<std::string>& aovs, const std::string& file,
                      int replicates) {
  Film film(image.width, image.height, aovs, replicates);
  const int count = image.uint_channel(kCountChannel);
  if (count < 0) throw InputError(file + ": no channel " + kCountChannel + " (not a checkpoint written by radiant render)");
  const int target = image.uint_channel(kTargetChannel);
  if (target < 0) throw InputError(file + ": channel " + kTargetChannel + ": missing from the checkpoint");
  for (size_t i = 0; i < film.m_pixels.size(); ++i) {
    film.m_pixels[i].radiance.n = image.uint_planes[count][i];
    film.m_pixels[i].pass_target = image.uint_planes[target][i];
  }
  for (const auto& state : state_fields(film)) {
    const std::string& name = state.first;
    const auto& field = state.second;
    const bool non_negative = name.find(".m2.") != std::string::npos || name == "state.depth.Z";
    get_double_plane(image, name, file, non_negative, [&film, &field](size_t i, double v) { field(film.m_pixels[i], film.m_extras[i]) = v; });
  }
  get_mask_planes(image, file, film.m_extras);
  const int R = film.m_replicates;
  if (R > 1)
    for (int r = 0; r < R; ++r)
      for (int c = 0; c < 3; ++c)
        get_double_plane(image, replicate_channel(r, c), file, false,
                         [&film, R, r, c](size_t i, double v) { film.m_replicate_sums[i * R + r][c] = v; });
  return film;
}

}  // namespace radiant
