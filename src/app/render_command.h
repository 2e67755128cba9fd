// `radiant render`'s command line (docs/command_line.md): its flags, read
// with CLI11 into a RenderCommand, and the options a render runs with once
// the scene's render block (or a resumed checkpoint) is merged under them.
#pragma once

#include <radiant/checkpoint.h>
#include <radiant/integrator.h>
#include <radiant/render.h>
#include <radiant/scene_file.h>
#include <radiant/shard.h>

#include <string>
#include <vector>

namespace radiant {

inline constexpr int kMaxSpp = 1 << 24;
// The usage lines at the top of `radiant render --help`.
extern const char* const kRenderUsage;

// What `radiant render` was asked to do.
struct RenderCommand {
  std::string scene_path, out_path, preview_path, stats_path, resume_path;
  RenderOptions flags;
  // Flags override the scene's render block, so remember which were given.
  struct Given {
    bool spp = false, estimator = false, sampler = false, replicates = false, seed = false, shadows = false, shading = false,
         selection = false, light_samples = false, bsdf_samples = false, cv_samples = false, exposure = false, aovs = false,
         resolution = false, target_error = false, min_spp = false, shard = false;
  } given;
  std::vector<std::string> aovs;
  RenderControl control;  // time limit, target error, min spp
  double checkpoint_seconds = 60.0;
  bool keep_state = false;
  Shard shard;                 // --shard K/N (docs/shards.md)
  bool strict_energy = false;  // the energy rule as an error (docs/materials.md)
  int seed = 0;                // read as an int, kept as RenderOptions::seed
  bool no_shadows = false;
  bool help = false;
};

// Reads `radiant render`'s arguments (after the word "render"); throws
// InputError naming the flag. --help sets `help`.
RenderCommand parse_render_command(const std::vector<std::string>& args);

// The render's options: the checkpoint's when resuming (only the spp cap and
// the target error may change), else the scene's render block with the
// flags over it. `control` takes the checkpoint's stopping rule on resume.
RenderOptions merge_options(const RenderCommand& cmd, const SceneDescription& desc, const Checkpoint* resumed,
                            RenderControl& control);

}  // namespace radiant
