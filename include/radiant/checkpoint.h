// Checkpoints: a render's state saved into its own EXR, and read back to
// continue it (`radiant render --resume OUT.exr`). The EXR's RGB is the image
// so far; its exact UINT channels hold the film (Film::to_image) and its
// header the options, the scene file and its digest (docs/long_renders.md).
#pragma once

#include <radiant/film.h>
#include <radiant/integrator.h>
#include <radiant/shard.h>

#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace radiant {

// What continuing a render needs besides the film.
struct RenderSettings {
  std::string scene_path;    // absolute
  std::string scene_digest;  // of the scene file's bytes
  std::string scene_files;   // the files it reads with their digests (io/scene_inputs.h); empty: not recorded
  // What the run was asked to write besides the EXR, kept by a resume.
  bool keep_state = false;   // --keep-state
  std::string preview_path;  // --preview, absolute; empty: none
  Shard shard;               // --shard K/N; whole: not a shard
  RenderOptions options;     // spp is the cap per pixel
  std::vector<std::string> aovs;
  double target_error = 0.0;
  int min_spp = 16;
  // Totals over the runs so far.
  double render_seconds = 0.0;
  uint64_t nonfinite_samples = 0;
};

// A digest of the file's bytes (64-bit, hex). Throws InputError naming the
// file when it cannot be read.
std::string file_digest(const std::string& path);
// The same digest of bytes already in memory: bytes_digest(contents of F)
// == file_digest(F).
std::string bytes_digest(std::string_view bytes);

// The header entries that describe `settings` (merged into an image's
// metadata when it is written with its state).
std::map<std::string, std::string> settings_metadata(const RenderSettings& settings);

// The header entries of a shard of a width x height image
// (docs/shards.md): shard "K/N", shard_tiles (how many it holds) and
// shard_interleave (kShardInterleave).
std::map<std::string, std::string> shard_metadata(const Shard& shard, int width, int height);

struct Checkpoint {
  RenderSettings settings;
  Film film;  // a shard's holds only its tiles (Film::hold_only)
};

// Reads a checkpoint. Throws InputError naming the file and the header entry
// or channel when it is not one radiant wrote with its state, or when the
// scene file is missing or has changed since.
Checkpoint read_checkpoint(const std::string& path);

// A shard as `radiant merge` reads it: the checkpoint (the scene file need
// not be there) and the file's header. Throws InputError naming the file
// and what is wrong: not a shard, damaged (state channels, samples outside
// its tiles), or unfinished (a checkpoint or an interrupted render).
struct ShardFile {
  Checkpoint checkpoint;
  std::map<std::string, std::string> metadata;
};
ShardFile read_shard(const std::string& path);

}  // namespace radiant
