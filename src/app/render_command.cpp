// `radiant render`'s flags and how they meet the scene's render block
// (app/render_command.h).
#include "app/render_command.h"

#include <radiant/error.h>

#include "tools/cli.h"

namespace radiant {

const char* const kRenderUsage =
    "usage: radiant render SCENE.json [-o OUT] [--preview PNG] [--spp N] [--estimator E]\n"
    "                      [--sampler S] [--replicates R] [--seed N] [--threads N] [--no-shadows]\n"
    "                      [--shading M] [--light-selection all|uniform|power] [--light-samples N]\n"
    "                      [--bsdf-samples N] [--cv-samples fixed|adaptive] [--resolution W H] [--aov LIST] [--exposure STOPS]\n"
    "                      [--stats-json FILE|-] [--time-limit S] [--target-error E] [--min-spp N]\n"
    "                      [--checkpoint S] [--keep-state] [--shard K/N] [--strict-energy] [--quiet]\n"
    "       radiant render --resume OUT.exr [-o OUT] [--spp N] [--time-limit S] [--target-error E] ...";

namespace {

// The flags of long renders: stopping, checkpoints and resuming
// (docs/long_renders.md).
void declare_control_flags(CommandLine& cli, RenderCommand& cmd) {
  RenderControl& c = cmd.control;
  cli.number<float>("--time-limit", c.time_limit_seconds, "Stops after S seconds of rendering, keeping the state",
                    [](double s) { return s > 0.0 ? "" : "must be a positive number of seconds"; })
      ->type_name("S > 0");
  cli.number<float>("--target-error", c.target_error, "Adaptive sampling down to this mean relative standard error",
                    [](double e) {
                      return e > 0.0 && e < 1.0 ? "" : "expected a relative standard error in (0, 1), e.g. 0.01";
                    })
      ->type_name("E in (0, 1)");
  cli.integer("--min-spp", c.min_spp, 1, kMaxSpp, "With --target-error: every pixel's first pass")
      ->default_str(std::to_string(RenderControl{}.min_spp));
  cli.number<float>("--checkpoint", cmd.checkpoint_seconds, "Writes the render so far every S seconds (0: never)",
                    [](double s) { return s >= 0.0 ? "" : "must be a number of seconds (0: no checkpoints)"; })
      ->type_name("S >= 0")
      ->default_str("60");
  cli.flag("--keep-state", cmd.keep_state, "A complete EXR keeps its state channels, to be resumed");
  cli.text("--resume", cmd.resume_path, "OUT.exr", "Continues a checkpoint; the scene and sampling come from it");
  cli.parsed(
      "--shard", cmd.shard, [](const std::string& v) { return parse_shard(v, "--shard"); }, "K/N",
      "Renders shard K of N of the 16x16 tiles, with its state, for radiant merge");
}

// "a|b|c" for --help.
std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : "|") + n;
  return out;
}

// Declares `radiant render`'s flags (docs/command_line.md) on `cli`.
void declare_render_flags(CommandLine& cli, RenderCommand& cmd, const RenderOptions& d) {
  RenderOptions& f = cmd.flags;
  cli.text("-o,--output", cmd.out_path, "OUT", "The output file; its extension chooses the format")
      ->default_str("SCENE with .exr");
  cli.text("--preview", cmd.preview_path, "PNG", "Also an 8-bit sRGB preview, scaled by --exposure");
  cli.integer("--spp", f.spp, 1, kMaxSpp, "Camera samples per pixel")->default_str(std::to_string(d.spp));
  cli.parsed("--estimator", f.estimator, parse_estimator, joined(estimator_names()), "How extended lights are integrated")
      ->default_str(to_string(d.estimator));
  cli.parsed("--sampler", f.sampler, parse_sampler_type, joined(sampler_type_names()), "The sample generator")
      ->default_str(to_string(d.sampler));
  cli.integer("--replicates", f.replicates, 1, kMaxReplicates, "Randomised replicates per pixel (quasi-random samplers)")
      ->default_str(std::to_string(d.replicates));
  cli.integer("--seed", cmd.seed, 0, 2147483647, "Seed of every sampler")->default_str(std::to_string(d.seed));
  cli.integer("--threads", f.threads, 0, 4096, "Worker threads (0: all cores); the pixels do not depend on it")
      ->default_str(std::to_string(d.threads));
  cli.flag("--no-shadows", cmd.no_shadows, "No shadow rays: every light reaches every surface");
  cli.parsed("--shading", f.shading, parse_shading_mode, joined(shading_mode_names()), "Shading mode")
      ->default_str(to_string(d.shading));
  cli.parsed("--light-selection", f.light_selection, parse_light_selection, joined(light_selection_names()),
             "Which extended lights each hit samples")
      ->default_str(to_string(d.light_selection));
  cli.integer("--light-samples", f.light_samples, 0, 4096, "Light samples per hit (per light with all; 2x for a light on its control variate)")
      ->default_str(std::to_string(d.light_samples));
  cli.integer("--bsdf-samples", f.bsdf_samples, 0, 4096, "BSDF samples per hit")
      ->default_str(std::to_string(d.bsdf_samples));
  cli.parsed(
         "--cv-samples", f.cv_samples, [](const std::string& v) { return parse_cv_samples(v); }, "fixed|adaptive|auto",
         "Control-variate samples per hit: 2x light samples, 16x where the pixel saw penumbra, or auto (adaptive with one such light)")
      ->default_str(to_string(d.cv_samples));
  cli.integer_pair("--resolution", f.resolution, 1, 32768, "Overrides camera.resolution")->default_str("the camera's");
  cli.parsed("--aov", cmd.aovs, parse_aov_list, "LIST of albedo,normal,depth,stderr", "Extra EXR channels");
  cli.number<float>("--exposure", f.exposure, "The PNG is scaled by 2^STOPS (the EXR never is)")
      ->type_name("STOPS")
      ->default_str("0");
  cli.text("--stats-json", cmd.stats_path, "FILE|-", "Also the performance figures as JSON (-: stdout)");
  declare_control_flags(cli, cmd);
  cli.flag("--strict-energy", cmd.strict_energy, "A material that reflects more than it receives is an error");
  cli.flag("-q,--quiet", f.quiet, "No progress bar");
  cli.footer("Defaults are radiant's: a scene's render block overrides them, and a flag overrides the render block.");
}

}  // namespace

RenderCommand parse_render_command(const std::vector<std::string>& args) {
  RenderCommand cmd;
  CommandLine cli("render", "", kRenderUsage);
  std::vector<std::string> scene;
  cli.positionals(scene, "SCENE.json", 1);
  declare_render_flags(cli, cmd, RenderOptions{});
  if (!cli.parse(args)) {
    cmd.help = true;
    return cmd;
  }
  if (!scene.empty()) cmd.scene_path = scene.front();
  cmd.flags.seed = uint64_t(cmd.seed);
  cmd.flags.shadows = !cmd.no_shadows;
  RenderCommand::Given& g = cmd.given;
  g.spp = cli.given("--spp"), g.estimator = cli.given("--estimator"), g.sampler = cli.given("--sampler");
  g.replicates = cli.given("--replicates"), g.seed = cli.given("--seed"), g.shadows = cli.given("--no-shadows");
  g.shading = cli.given("--shading"), g.selection = cli.given("--light-selection");
  g.light_samples = cli.given("--light-samples"), g.bsdf_samples = cli.given("--bsdf-samples");
  g.cv_samples = cli.given("--cv-samples");
  g.exposure = cli.given("--exposure"), g.aovs = cli.given("--aov"), g.resolution = cli.given("--resolution");
  g.target_error = cli.given("--target-error"), g.min_spp = cli.given("--min-spp"), g.shard = cli.given("--shard");
  return cmd;
}

RenderOptions merge_options(const RenderCommand& cmd, const SceneDescription& desc, const Checkpoint* resumed,
                            RenderControl& control) {
  const RenderOptions& flags = cmd.flags;
  const RenderCommand::Given& given = cmd.given;
  RenderOptions options;
  const bool progressive = control.time_limit_seconds > 0.0 || control.target_error > 0.0;
  if (resumed) {
    options = resumed->settings.options;
    if (!given.target_error) control.target_error = resumed->settings.target_error;
    control.min_spp = resumed->settings.min_spp;
    if (given.spp && flags.spp != options.spp && options.sampler == SamplerType::Stratified)
      throw InputError("--spp: the stratified sampler's strata are fixed by the checkpoint's spp (" +
                       std::to_string(options.spp) + ")");
    const uint32_t drawn = resumed->film.max_samples();
    if (given.spp && uint32_t(flags.spp) < drawn)
      throw InputError("--spp: " + std::to_string(flags.spp) + " is below the " + std::to_string(drawn) +
                       " samples per pixel the checkpoint has already drawn");
    if (given.spp) options.spp = flags.spp;
  } else {
    apply_render_block(desc.render, options);
    // A time limit or a target error renders as long as it takes: the spp
    // cap is --spp when given, not the scene's fixed count.
    if (progressive) options.spp = given.spp ? flags.spp : kMaxSpp;
    if (given.spp) options.spp = flags.spp;
    if (given.estimator) options.estimator = flags.estimator;
    if (given.sampler) options.sampler = flags.sampler;
    if (given.replicates) options.replicates = flags.replicates;
    if (given.seed) options.seed = flags.seed;
    if (given.shadows) options.shadows = flags.shadows;
    if (given.shading) options.shading = flags.shading;
    if (given.selection) options.light_selection = flags.light_selection;
    if (given.light_samples) options.light_samples = flags.light_samples;
    if (given.bsdf_samples) options.bsdf_samples = flags.bsdf_samples;
    if (given.cv_samples) options.cv_samples = flags.cv_samples;
    options.resolution = flags.resolution;
  }
  if (given.exposure) options.exposure = flags.exposure;
  options.threads = flags.threads;
  options.quiet = flags.quiet;
  return options;
}

}  // namespace radiant
