#include <radiant/checkpoint.h>
#include <radiant/error.h>
#include <radiant/film.h>
#include <radiant/hash.h>
#include <radiant/image_io.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>

namespace radiant {

namespace {

// The digest's state: the bytes eight at a time (the tail zero-padded), then
// the length. Every block but the last is a multiple of 8 bytes long.
class Digest {
 public:
  void add(const char* bytes, size_t size) {
    size_t i = 0;
    // Whole words: on a little-endian machine a word's bytes are in order.
    if constexpr (std::endian::native == std::endian::little)
      for (; i + 8 <= size; i += 8) {
        uint64_t word;
        std::memcpy(&word, bytes + i, 8);
        m_h = hash_values(m_h, word);
      }
    for (; i < size; i += 8) {
      uint64_t word = 0;
      for (size_t b = i; b < std::min(size, i + 8); ++b)
        word |= uint64_t(static_cast<unsigned char>(bytes[b])) << (8 * (b - i));
      m_h = hash_values(m_h, word);
    }
    m_total += uint64_t(size);
  }
  std::string hex() const {
    char hex[17];
    std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(hash_values(m_h, m_total)));
    return hex;
  }

 private:
  uint64_t m_h = hash_values(0x5ce7e5u);
  uint64_t m_total = 0;
};

}  // namespace

std::string file_digest(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot read the file");
  Digest digest;
  char buffer[1 << 14];
  while (in) {
    in.read(buffer, sizeof buffer);
    digest.add(buffer, size_t(in.gcount()));
  }
  return digest.hex();
}

std::string bytes_digest(std::string_view bytes) {
  Digest digest;
  digest.add(bytes.data(), bytes.size());
  return digest.hex();
}

namespace {

std::string format_double(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

std::string join(const std::vector<std::string>& items) {
  std::string s;
  for (const auto& item : items) s += (s.empty() ? "" : ",") + item;
  return s;
}

// The checkpoint's header, read with the file and the entry named in errors.
class Header {
 public:
  Header(const Image& image, std::string file) : m_image(image), m_file(std::move(file)) {}
  const std::string& text(const std::string& key) const {
    const auto it = m_image.metadata.find(key);
    if (it == m_image.metadata.end()) fail(key, "missing (not a checkpoint written by radiant render)");
    return it->second;
  }
  uint64_t integer(const std::string& key, uint64_t hi) const {
    const std::string& v = text(key);
    try {
      size_t used = 0;
      const unsigned long long n = std::stoull(v, &used);
      if (used == v.size() && n <= hi && v.find('-') == std::string::npos) return n;
    } catch (const std::exception&) {
    }
    fail(key, "expected an integer in [0, " + std::to_string(hi) + "], got '" + v + "'");
  }
  double number(const std::string& key) const {
    const std::string& v = text(key);
    try {
      size_t used = 0;
      const double x = std::stod(v, &used);
      if (used == v.size() && std::isfinite(x) && x >= 0.0) return x;
    } catch (const std::exception&) {
    }
    fail(key, "expected a non-negative number, got '" + v + "'");
  }
  template <typename Parse>
  auto named(const std::string& key, Parse parse) const {
    const std::string& v = text(key);
    try {
      return parse(v);
    } catch (const InputError& e) {
      fail(key, e.what());
    }
  }
  [[noreturn]] void fail(const std::string& key, const std::string& why) const {
    throw InputError(m_file + ": header radiant:" + key + ": " + why);
  }

 private:
  const Image& m_image;
  std::string m_file;
};

// The keys a checkpoint written before radiant recorded them lacks: no
// files recorded (the resume records them as they are now), no state kept,
// no preview.
void read_output_settings(const Image& image, const Header& h, RenderSettings& s) {
  const auto optional = [&image](const std::string& key, const std::string& fallback) {
    const auto it = image.metadata.find(key);
    return it == image.metadata.end() ? fallback : it->second;
  };
  s.scene_files = optional("scene_files", "");
  const std::string keep = optional("keep_state", "off");
  if (keep != "on" && keep != "off") h.fail("keep_state", "expected on or off, got '" + keep + "'");
  s.keep_state = keep == "on";
  const std::string preview = optional("preview", "none");
  s.preview_path = preview == "none" ? "" : preview;
}

}  // namespace

std::map<std::string, std::string> settings_metadata(const RenderSettings& s) {
  std::map<std::string, std::string> m = {
      {"state", "resumable"},
      {"scene_path", s.scene_path},
      {"scene_digest", s.scene_digest},
      {"scene_files", s.scene_files},
      {"keep_state", s.keep_state ? "on" : "off"},
      {"preview", s.preview_path.empty() ? "none" : s.preview_path},
      {"aovs", s.aovs.empty() ? "none" : join(s.aovs)},
      {"exposure", format_double(s.options.exposure)},
      {"target_error", format_double(s.target_error)},
      {"min_spp", std::to_string(s.min_spp)},
      {"render_time_total_seconds", format_double(s.render_seconds)},
      {"nonfinite_samples_total", std::to_string(s.nonfinite_samples)},
  };
  return m;
}

std::map<std::string, std::string> shard_metadata(const Shard& shard, int width, int height) {
  const std::vector<int> owner = tile_shards(width, height, shard.count);
  return {{"shard", to_string(shard)},
          {"shard_tiles", std::to_string(std::count(owner.begin(), owner.end(), shard.index))},
          {"shard_interleave", kShardInterleave}};
}

namespace {

// A shard's film holds its tiles only: no other pixel may have a sample.
void read_shard_keys(const Image& image, const Header& h, Shard& shard, Film& film) {
  if (!image.metadata.count("shard")) return;
  shard = h.named("shard", [](const std::string& v) { return parse_shard(v, "shard"); });
  if (h.text("shard_interleave") != kShardInterleave)
    h.fail("shard_interleave", "expected '" + std::string(kShardInterleave) + "', got '" + h.text("shard_interleave") + "'");
  const std::string tiles = shard_metadata(shard, image.width, image.height).at("shard_tiles");
  if (h.text("shard_tiles") != tiles)
    h.fail("shard_tiles", "expected " + tiles + " tiles for shard " + to_string(shard) + " of a " +
                              std::to_string(image.width) + "x" + std::to_string(image.height) + " image, got '" +
                              h.text("shard_tiles") + "'");
  std::vector<uint8_t> mask = shard_pixel_mask(image.width, image.height, shard);
  for (size_t i = 0; i < mask.size(); ++i)
    if (!mask[i] && (film.pixel(i).radiance.n != 0 || film.pixel(i).pass_target != 0))
      h.fail("shard", "damaged: pixel (" + std::to_string(i % size_t(image.width)) + ", " +
                          std::to_string(i / size_t(image.width)) + ") lies outside shard " + to_string(shard) +
                          "'s tiles but has samples");
  film.hold_only(std::move(mask));
}

// Everything read_checkpoint() reads but the scene file's digest.
Checkpoint read_state(const Image& image, const std::string& path) {
  const Header h(image, path);
  if (h.text("state") != "resumable") h.fail("state", "not 'resumable'");
  RenderSettings s;
  s.scene_path = h.text("scene_path");
  s.scene_digest = h.text("scene_digest");
  read_output_settings(image, h, s);
  RenderOptions& o = s.options;
  o.spp = static_cast<int>(h.integer("spp", 1u << 24));
  if (o.spp < 1) h.fail("spp", "must be at least 1");
  o.estimator = h.named("estimator", parse_estimator);
  o.sampler = h.named("sampler", parse_sampler_type);
  // Checkpoints from before replicates have none: one randomisation.
  o.replicates = image.metadata.count("replicates") ? static_cast<int>(h.integer("replicates", kMaxReplicates)) : 1;
  if (o.replicates < 1) h.fail("replicates", "must be at least 1");
  o.seed = h.integer("seed", 2147483647u);
  o.shading = h.named("shading", parse_shading_mode);
  const std::string& shadows = h.text("shadows");
  if (shadows != "on" && shadows != "off") h.fail("shadows", "expected on or off, got '" + shadows + "'");
  o.shadows = shadows == "on";
  o.light_selection = h.named("light_selection", parse_light_selection);
  o.light_samples = static_cast<int>(h.integer("light_samples", 4096));
  o.bsdf_samples = static_cast<int>(h.integer("bsdf_samples", 4096));
  // Checkpoints from before adaptive control-variate samples had a fixed n;
  // the header records the rule a render used (auto resolved).
  o.cv_samples = image.metadata.count("cv_samples") ? h.named("cv_samples", parse_cv_samples) : CvSamples::Fixed;
  o.exposure = static_cast<float>(h.number("exposure"));
  o.resolution = std::make_pair(image.width, image.height);
  s.aovs = h.named("aovs", [](const std::string& v) { return v == "none" ? std::vector<std::string>{} : parse_aov_list(v); });
  s.target_error = h.number("target_error");
  s.min_spp = static_cast<int>(h.integer("min_spp", 1u << 24));
  s.render_seconds = h.number("render_time_total_seconds");
  s.nonfinite_samples = h.integer("nonfinite_samples_total", UINT64_MAX);
  Film film = Film::from_image(image, s.aovs, path, effective_replicates(o.sampler, o.replicates));
  read_shard_keys(image, h, s.shard, film);
  return {std::move(s), std::move(film)};
}

}  // namespace

Checkpoint read_checkpoint(const std::string& path) {
  const Image image = read_image(path);
  Checkpoint c = read_state(image, path);
  const Header h(image, path);
  const RenderSettings& s = c.settings;
  std::string digest;
  try {
    digest = file_digest(s.scene_path);
  } catch (const InputError&) {
    h.fail("scene_path", "the scene file " + s.scene_path + " cannot be read");
  }
  if (digest != s.scene_digest)
    h.fail("scene_digest", "the scene file " + s.scene_path + " has changed since the checkpoint was written");
  return c;
}

ShardFile read_shard(const std::string& path) {
  Image image = read_image(path);
  const Header h(image, path);
  if (!image.metadata.count("shard"))
    throw InputError(path + ": header radiant:shard: missing (not a shard written by radiant render --shard)");
  Checkpoint c = read_state(image, path);
  const std::string& end = h.text("render_end");
  if (end != "complete" && end != "time_limit")
    h.fail("render_end", "the shard is unfinished ('" + end + "'); continue it with radiant render --resume " + path);
  return {std::move(c), std::move(image.metadata)};
}

}  // namespace radiant
