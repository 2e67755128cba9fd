// radiant merge SHARD.exr... -o OUT [--preview PNG] [--partial]
// Puts the shards of one render (`radiant render --shard K/N`) back
// together: the image a single process would have written (docs/shards.md).
#include "tools/cli.h"
#include "tools/commands.h"

#include <radiant/checkpoint.h>
#include <radiant/image_io.h>
#include <radiant/shard.h>

#include "io/output_file.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>
#include <sstream>

namespace radiant {

namespace {

const char* kMergeUsage = "usage: radiant merge SHARD.exr... -o OUT [--preview PNG] [--partial] [--quiet]";

// The header keys that may differ from shard to shard (each shard's own
// samples, rays, time and preview); every other key must be the same.
const std::set<std::string> kPerShardKeys = {
    "shard",          "shard_tiles",        "render_time_seconds", "render_time_total_seconds", "rays_per_second",
    "rays_traced",    "nonfinite_samples",  "nonfinite_samples_total", "samples_min", "samples_max",
    "samples_total",  "mean_relative_stderr", "render_end",      "preview"};

// As render_metadata() and settings_metadata() format their numbers.
std::string format_double(double v, int precision) {
  std::ostringstream os;
  os.precision(precision);
  os << v;
  return os.str();
}

struct Loaded {
  std::string path;
  ShardFile file;
  const Shard& shard() const { return file.checkpoint.settings.shard; }
  const Film& film() const { return file.checkpoint.film; }
  // A header entry that read_shard() does not read itself, as a number.
  double number(const std::string& key) const {
    const auto it = file.metadata.find(key);
    const std::string v = it == file.metadata.end() ? "" : it->second;
    try {
      size_t used = 0;
      const double x = std::stod(v, &used);
      if (used == v.size() && std::isfinite(x) && x >= 0.0) return x;
    } catch (const std::exception&) {
    }
    throw InputError(path + ": header radiant:" + key + ": expected a non-negative number, got '" + v + "'");
  }
  bool time_limit() const { return file.metadata.at("render_end") == "time_limit"; }
};

// Every shard is of the same render as the first, and no two are the same shard.
void check_same_render(const std::vector<Loaded>& shards) {
  const Loaded& first = shards.front();
  std::vector<const Loaded*> by_index(size_t(first.shard().count), nullptr);
  for (const Loaded& s : shards) {
    if (s.film().width() != first.film().width() || s.film().height() != first.film().height())
      throw InputError(s.path + ": " + std::to_string(s.film().width()) + "x" + std::to_string(s.film().height()) +
                       " pixels, but " + first.path + " is " + std::to_string(first.film().width()) + "x" +
                       std::to_string(first.film().height()) + " (shards of different renders)");
    if (s.shard().count != first.shard().count)
      throw InputError(s.path + ": header radiant:shard: " + to_string(s.shard()) + " is one of " +
                       std::to_string(s.shard().count) + " shards, " + first.path + " one of " +
                       std::to_string(first.shard().count));
    std::set<std::string> keys;
    for (const auto& entry : s.file.metadata) keys.insert(entry.first);
    for (const auto& entry : first.file.metadata) keys.insert(entry.first);
    for (const std::string& key : keys) {
      if (kPerShardKeys.count(key)) continue;
      const auto a = s.file.metadata.find(key), b = first.file.metadata.find(key);
      const std::string va = a == s.file.metadata.end() ? "(missing)" : "'" + a->second + "'";
      const std::string vb = b == first.file.metadata.end() ? "(missing)" : "'" + b->second + "'";
      if (va != vb)
        throw InputError(s.path + ": header radiant:" + key + " is " + va + ", but " + first.path + " has " + vb +
                         " (shards of different renders)");
    }
    const Loaded*& slot = by_index[size_t(s.shard().index)];
    if (slot)
      throw InputError(s.path + ": shard " + to_string(s.shard()) + " overlaps " + slot->path +
                       " (the same shard twice)");
    slot = &s;
  }
}

// "3,7,12-14": tile numbers, row-major, as ranges.
std::string tile_ranges(const std::vector<int>& tiles) {
  std::string out;
  for (size_t i = 0; i < tiles.size();) {
    size_t j = i;
    while (j + 1 < tiles.size() && tiles[j + 1] == tiles[j] + 1) ++j;
    out += (out.empty() ? "" : ",") + std::to_string(tiles[i]) + (j > i ? "-" + std::to_string(tiles[j]) : "");
    i = j + 1;
  }
  return out;
}

// The shards' header with what a single render of the whole film would
// record: the film's own summaries, the sums of samples, rays and time.
std::map<std::string, std::string> merged_metadata(const std::vector<Loaded>& shards, const Film& film,
                                                   bool with_state, const std::string& preview) {
  std::map<std::string, std::string> m = shards.front().file.metadata;
  double seconds = 0.0, total_seconds = 0.0;
  uint64_t rays = 0, nonfinite = 0, nonfinite_total = 0;
  bool time_limit = false;
  for (const Loaded& s : shards) {
    seconds += s.number("render_time_seconds");
    total_seconds += s.file.checkpoint.settings.render_seconds;
    rays += uint64_t(s.number("rays_traced"));
    nonfinite += uint64_t(s.number("nonfinite_samples"));
    nonfinite_total += s.file.checkpoint.settings.nonfinite_samples;
    time_limit = time_limit || s.time_limit();
  }
  for (const char* key : {"shard", "shard_tiles", "shard_interleave"}) m.erase(key);
  m["render_time_seconds"] = format_double(seconds, 9);
  m["rays_traced"] = std::to_string(rays);
  m["rays_per_second"] = format_double(seconds > 0.0 ? double(rays) / seconds : 0.0, 9);
  m["nonfinite_samples"] = std::to_string(nonfinite);
  m["mean_relative_stderr"] = format_double(film.mean_relative_error(), 9);
  m["samples_min"] = std::to_string(film.min_samples());
  m["samples_max"] = std::to_string(film.max_samples());
  m["samples_total"] = std::to_string(film.total_samples());
  m["render_end"] = time_limit ? "time_limit" : "complete";
  m["render_time_total_seconds"] = format_double(total_seconds, 17);
  m["nonfinite_samples_total"] = std::to_string(nonfinite_total);
  m["preview"] = preview.empty() ? "none" : std::filesystem::absolute(preview).lexically_normal().string();
  if (!with_state)
    for (const auto& entry : settings_metadata(RenderSettings{})) m.erase(entry.first);
  return m;
}

}  // namespace

int run_merge(const std::vector<std::string>& argv) {
  CommandLine cli("merge", "merge: ", kMergeUsage);
  std::vector<std::string> files;
  std::string out, preview;
  bool partial = false, quiet = false;
  cli.positionals(files, "SHARD.exr", kMaxShards);
  cli.text("-o,--output", out, "OUT", "The merged image; its extension chooses the format");
  cli.text("--preview", preview, "PNG", "Also an 8-bit sRGB preview, scaled by the shards' --exposure");
  cli.flag("--partial", partial, "Merges an incomplete set, naming the missing tiles");
  cli.flag("-q,--quiet", quiet, "No summary line");
  if (!cli.parse(argv)) return 0;
  if (files.empty()) cli.fail("expected the shards' EXR files (see radiant merge --help)");
  if (out.empty()) cli.fail("-o: the merged image's file is required");

  // Outputs first: writable, and none of them a shard.
  check_output_path(out, "-o");
  if (!preview.empty()) check_output_path(preview, "--preview");
  std::vector<NamedPath> inputs;
  for (const std::string& f : files) inputs.push_back({"a shard", f});
  prepare_outputs({{"-o", out}, {"--preview", preview}}, inputs);

  // The shards, checked against each other.
  std::vector<Loaded> shards;
  for (const std::string& f : files) shards.push_back({f, read_shard(f)});
  check_same_render(shards);
  const Loaded& first = shards.front();
  const int count = first.shard().count;
  std::vector<uint8_t> given(size_t(count), 0);
  for (const Loaded& s : shards) given[size_t(s.shard().index)] = 1;
  std::vector<std::string> missing;
  for (int k = 0; k < count; ++k)
    if (!given[size_t(k)]) missing.push_back(to_string(Shard{k, count}));
  if (!missing.empty() && !partial)
    throw InputError("merge: shard " + missing.front() + " is missing (" + std::to_string(shards.size()) + " of " +
                     std::to_string(count) + " shards given; --partial merges what is there): nothing written");

  // The whole film, each pixel's state from the shard that holds it.
  const Film& f0 = first.film();
  Film film(f0.width(), f0.height(), f0.aovs(), f0.replicates());
  std::vector<uint8_t> held(film.pixel_count(), 0);
  for (const Loaded& s : shards)
    for (size_t i = 0; i < film.pixel_count(); ++i)
      if (s.film().holds(i)) {
        film.copy_pixel(s.film(), i);
        held[i] = 1;
      }
  if (!missing.empty()) film.hold_only(held);

  const RenderSettings& settings = first.file.checkpoint.settings;
  bool time_limit = false;
  for (const Loaded& s : shards) time_limit = time_limit || s.time_limit();
  const bool with_state = missing.empty() && keeps_uint_channels(out) && (settings.keep_state || time_limit);
  Image image = film.to_image(with_state);
  image.metadata = merged_metadata(shards, film, with_state, preview);
  std::vector<int> missing_tiles;
  if (!missing.empty()) {
    const std::vector<int> owner = tile_shards(film.width(), film.height(), count);
    for (size_t t = 0; t < owner.size(); ++t)
      if (!given[size_t(owner[t])]) missing_tiles.push_back(int(t));
    std::string names;
    for (const std::string& m : missing) names += (names.empty() ? "" : ",") + m;
    image.metadata["missing_shards"] = names;
    image.metadata["missing_tiles"] = tile_ranges(missing_tiles);
    std::fprintf(stderr,
                 "radiant: warning: merge: %zu of %d shards missing (%s): %zu of %zu 16x16 tiles are black "
                 "(header: missing_shards, missing_tiles)\n",
                 missing.size(), count, names.c_str(), missing_tiles.size(), owner.size());
  }
  std::vector<std::string> outputs = {out};
  if (!preview.empty()) outputs.push_back(preview);
  write_images(image, outputs, settings.options.exposure);
  if (!quiet)
    std::printf("wrote %s%s%s (%dx%d, %zu of %d shards, %u-%u spp)\n", out.c_str(), preview.empty() ? "" : " and ",
                preview.c_str(), film.width(), film.height(), shards.size(), count, film.min_samples(),
                film.max_samples());
  return 0;
}

}  // namespace radiant
