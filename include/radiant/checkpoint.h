// Checkpoints: a render's state saved into its own EXR, and read back to
// continue it (`radiant render --resume OUT.exr`). The EXR's RGB is the image
// so far; its exact UINT channels hold the film (Film::to_image) and its
// header the options, the scene file and its digest (docs/long_renders.md).
#pragma once

#include <radiant/film.h>
#include <radiant/integrator.h>

#include <map>
#include <string>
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

// The header entries that describe `settings` (merged into an image's
// metadata when it is written with its state).
std::map<std::string, std::string> settings_metadata(const RenderSettings& settings);

struct Checkpoint {
  RenderSettings settings;
  Film film;
};

// Reads a checkpoint. Throws InputError naming the file and the header entry
// or channel when it is not one radiant wrote with its state, or when the
// scene file is missing or has changed since.
Checkpoint read_checkpoint(const std::string& path);

}  // namespace radiant
