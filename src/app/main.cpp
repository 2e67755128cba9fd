// radiant's command line (SPEC.md): argument parsing, the top-level catch and
// the exit codes (0 success, 1 render failure, 2 bad input or usage).
#include <radiant/checkpoint.h>
#include <radiant/error.h>
#include <radiant/image_io.h>
#include <radiant/memory_budget.h>
#include <radiant/render.h>
#include <radiant/scene_file.h>
#include <radiant/scene_loader.h>

#include <malloc.h>
#include <signal.h>
#include <sys/resource.h>

#include <nlohmann/json.hpp>

#include <atomic>
#include <chrono>
#include <optional>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <thread>
#include <string>
#include <vector>

#include "app/progress_bar.h"
#include "app/render_command.h"
#include "app/render_job.h"
#include "app/signal_watcher.h"
#include "io/output_file.h"
#include "io/scene_inputs.h"
#include "tools/commands.h"

namespace radiant {
namespace {

const char* kOtherUsage =
    "       radiant compare|converge|lobe|merge ...   (see radiant COMMAND --help)\n"
    "       radiant --help | --version\n";

std::string replace_extension(const std::string& path, const std::string& ext) {
  return std::filesystem::path(path).replace_extension(ext).string();
}

// Peak resident memory of this process so far, in bytes.
uint64_t peak_rss_bytes() {
  rusage usage{};
  if (getrusage(RUSAGE_SELF, &usage) != 0) return 0;
  return uint64_t(usage.ru_maxrss) * 1024u;  // Linux reports KiB
}

// The figures --stats-json writes (docs/command_line.md): what the
// performance benchmarks read (docs/performance.md).
nlohmann::json stats_json(const std::string& scene_path, const Scene& scene, const RenderOptions& options,
                          const RenderResult& result, double load_and_build) {
  const RenderStats& stats = result.stats;
  const uint32_t lo = result.film.min_samples(), hi = result.film.max_samples();
  size_t triangles = 0;
  for (const auto& mesh : scene.meshes) triangles += mesh->triangle_count();
  const double bvh = scene.build_seconds();
  const double per_s = stats.seconds > 0.0 ? 1.0 / stats.seconds : 0.0;
  const unsigned threads =
      options.threads > 0 ? unsigned(options.threads) : std::max(1u, std::thread::hardware_concurrency());
  return {
      {"scene", scene_path},
      {"width", scene.camera.width()},
      {"height", scene.camera.height()},
      {"spp", options.spp},
      {"estimator", to_string(options.estimator)},
      {"sampler", to_string(options.sampler)},
      {"replicates", result.film.replicates()},
      {"threads", threads},
      {"triangles", triangles},
      {"load_seconds", std::max(0.0, load_and_build - bvh)},
      {"bvh_build_seconds", bvh},
      {"render_seconds", stats.seconds},
      {"render_end", to_string(result.end)},
      {"camera_samples", stats.camera_samples},
      {"samples_per_second", double(stats.camera_samples) * per_s},
      {"samples_per_pixel_min", lo},
      {"samples_per_pixel_max", hi},
      {"rays", {{"camera", stats.camera_rays}, {"shadow", stats.shadow_rays}, {"bsdf", stats.bsdf_rays},
                {"total", stats.rays()}}},
      {"rays_per_second", double(stats.rays()) * per_s},
      {"mean_relative_stderr", stats.mean_relative_stderr},
      {"nonfinite_samples", stats.nonfinite_samples},
      {"peak_rss_bytes", peak_rss_bytes()},
  };
}

// Before rendering: no output is an input or another output (by file
// identity), the files the scene reads are those a resumed checkpoint
// recorded, and what killed runs left in the output directories goes.
void check_render_files(const RenderCommand& cmd, const SceneDescription& desc, const Scene& scene,
                        const Checkpoint* resumed) {
  std::vector<NamedPath> inputs = {{"the scene", desc.file}};
  for (const std::string& file : scene_input_files(desc, &scene.input_files))
    inputs.push_back({"a file the scene reads", file});
  // Resuming into the checkpoint itself is the usual case.
  if (resumed && file_identity(cmd.resume_path) != file_identity(cmd.out_path))
    inputs.push_back({"the checkpoint being resumed", cmd.resume_path});
  const std::vector<NamedPath> outputs = {
      {"-o", cmd.out_path}, {"--preview", cmd.preview_path}, {"--stats-json", cmd.stats_path}};
  if (resumed && !resumed->settings.scene_files.empty())
    check_scene_files(resumed->settings.scene_files, desc, cmd.resume_path, &scene.input_files);
  prepare_outputs(outputs, inputs, true);
}

// A shard (docs/shards.md) is written with its state, so only into an EXR,
// and it cannot be adaptive: the pass plan of --target-error is made from
// the whole film, which no shard has.
void check_shard(const Shard& shard, const RenderControl& control, const std::string& out_path) {
  if (shard.whole()) return;
  if (control.target_error > 0.0)
    throw InputError("--shard: cannot be combined with --target-error (the adaptive pass plan needs the whole film; "
                     "render shards with a fixed --spp or --time-limit)");
  if (!keeps_uint_channels(out_path))
    throw InputError("--shard: -o " + out_path + ": a shard keeps its state, so it must be an EXR");
}

int run_render(const std::vector<std::string>& args, RenderJob* job) {
  RenderCommand cmd = parse_render_command(args);
  if (cmd.help) return 0;
  std::string &scene_path = cmd.scene_path, &out_path = cmd.out_path, &preview_path = cmd.preview_path;
  const std::string &stats_path = cmd.stats_path, &resume_path = cmd.resume_path;
  const RenderCommand::Given& given = cmd.given;

  // From here on SIGINT and SIGTERM stop the render and keep what it has
  // (before any thread starts, so that every thread has them blocked).
  SignalWatcher signals;

  // A resumed render takes its scene and settings from the checkpoint; only
  // how long it runs and where it writes can change.
  std::optional<Checkpoint> resumed;
  if (!resume_path.empty()) {
    if (!scene_path.empty()) throw InputError("--resume: the scene comes from the checkpoint; give no SCENE.json");
    const std::pair<bool, const char*> fixed[] = {
        {given.estimator, "--estimator"}, {given.sampler, "--sampler"}, {given.replicates, "--replicates"},
        {given.seed, "--seed"},
        {given.shadows, "--no-shadows"}, {given.shading, "--shading"}, {given.selection, "--light-selection"},
        {given.light_samples, "--light-samples"}, {given.bsdf_samples, "--bsdf-samples"},
        {given.cv_samples, "--cv-samples"},
        {given.resolution, "--resolution"}, {given.aovs, "--aov"}, {given.min_spp, "--min-spp"},
        {given.shard, "--shard"}};
    for (const auto& [set, flag] : fixed)
      if (set) throw InputError(std::string(flag) + ": cannot change when resuming (the checkpoint fixes it)");
    resumed = read_checkpoint(resume_path);
    scene_path = resumed->settings.scene_path;
    if (out_path.empty()) out_path = resume_path;
    // What the first run was asked to write, it writes again.
    if (preview_path.empty()) preview_path = resumed->settings.preview_path;
    cmd.keep_state = cmd.keep_state || resumed->settings.keep_state;
  }
  if (scene_path.empty()) throw InputError("render: missing SCENE.json (see radiant --help)");
  if (out_path.empty()) out_path = replace_extension(scene_path, ".exr");

  // Load the scene and merge its render block with the flags.
  const auto load_start = std::chrono::steady_clock::now();
  SceneDescription desc = parse_scene_file(scene_path);
  // Fail before rendering, not after, when an output cannot be written.
  check_output_path(out_path, "-o");
  if (!preview_path.empty()) check_output_path(preview_path, "--preview");
  std::optional<OutputFile> stats_out;
  if (!stats_path.empty()) stats_out = resolve_output(stats_path, "--stats-json", true);
  RenderControl control = cmd.control;
  const RenderOptions options = merge_options(cmd, desc, resumed ? &*resumed : nullptr, control);
  const Shard shard = resumed ? resumed->settings.shard : cmd.shard;
  check_shard(shard, control, out_path);
  if (job) job->start(scene_path, desc, options, cmd.strict_energy);
  Scene scene = build_scene(desc, {.strict_energy = cmd.strict_energy});
  check_render_files(cmd, desc, scene, resumed ? &*resumed : nullptr);
  // Loading frees as much as it keeps (the OBJ parser's copy of the file);
  // hand that back to the system before rendering.
  malloc_trim(0);
  const double load_and_build =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - load_start).count();
  if (options.resolution) {
    CameraDesc c = scene.camera.desc();
    c.width_px = options.resolution->first;
    c.height_px = options.resolution->second;
    scene.camera = Camera(c);
  }
  const std::vector<std::string>& film_aovs = resumed ? resumed->settings.aovs : cmd.aovs;
  int aov_channels = 0;
  for (const std::string& aov : film_aovs) aov_channels += aov == "depth" ? 1 : 3;
  check_render_memory(scene.camera.width(), scene.camera.height(), aov_channels,
                      resumed ? resume_path : cmd.flags.resolution ? "--resolution" : desc.camera.where("resolution"),
                      effective_replicates(options.sampler, options.replicates));
  // Warnings wait until the scene has passed every check, so that bad input
  // still prints exactly one line.
  for (std::string& w : render_warnings(scene, options)) scene.warnings.push_back(std::move(w));
  print_warnings(scene);

  RenderSettings settings;
  if (resumed) {
    settings = resumed->settings;
    settings.options = options;
    if (settings.scene_files.empty()) settings.scene_files = scene_files_digest(desc, &scene.input_files);
  } else {
    settings.scene_path = std::filesystem::absolute(scene_path).lexically_normal().string();
    settings.scene_digest = file_digest(scene_path);
    settings.scene_files = scene_files_digest(desc, &scene.input_files);
    settings.options = options;
    settings.aovs = cmd.aovs;
  }
  settings.keep_state = cmd.keep_state;
  settings.shard = shard;
  settings.preview_path =
      preview_path.empty() ? "" : std::filesystem::absolute(preview_path).lexically_normal().string();
  settings.target_error = control.target_error;
  settings.min_spp = control.min_spp;
  Film film = resumed ? std::move(resumed->film)
                      : Film(scene.camera.width(), scene.camera.height(), settings.aovs,
                             effective_replicates(options.sampler, options.replicates));
  if (!resumed && !shard.whole()) film.hold_only(shard_pixel_mask(film.width(), film.height(), shard));
  resumed.reset();
  if (job) {
    job->loaded(film);
    control.executor = job->executor();
  }

  std::vector<std::string> outputs = {out_path};
  if (!preview_path.empty()) outputs.push_back(preview_path);
  const bool can_checkpoint = keeps_uint_channels(out_path);
  // The image of a film with its header; with the state when it may continue.
  const auto image_of = [&](const Film& film, RenderEnd end, const RenderStats& stats, bool with_state) {
    Image image = film.to_image(with_state);
    image.metadata = render_metadata(scene, options, film, end, stats);
    RenderSettings totals = settings;
    totals.render_seconds += stats.seconds;
    totals.nonfinite_samples += stats.nonfinite_samples;
    image.metadata["nonfinite_samples"] = std::to_string(totals.nonfinite_samples);
    if (with_state)
      for (auto& [k, v] : settings_metadata(totals)) image.metadata[k] = v;
    if (!shard.whole())
      for (auto& [k, v] : shard_metadata(shard, film.width(), film.height())) image.metadata[k] = v;
    return image;
  };

  ProgressBar bar(!options.quiet);
  control.interrupt = &signals.interrupt();
  if (signals.interrupt()) {
    // Interrupted while loading: there is nothing to keep yet.
    std::fprintf(stderr, "radiant: interrupted by %s before rendering: nothing written\n",
                 signals.signal() == SIGTERM ? "SIGTERM" : "SIGINT");
    return 128 + signals.signal();
  }
  control.progress = [&bar](double f, uint64_t samples) { bar.update(f, samples); };
  const auto render_start = std::chrono::steady_clock::now();
  if (can_checkpoint && cmd.checkpoint_seconds > 0.0) {
    control.checkpoint_seconds = cmd.checkpoint_seconds;
    control.checkpoint = [&](const Film& f) {
      RenderStats so_far;
      so_far.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - render_start).count();
      Image image = image_of(f, RenderEnd::Interrupted, so_far, true);
      image.metadata["render_end"] = "checkpoint";
      write_images(image, outputs, options.exposure);
    };
  }
  RenderResult result = render_film(scene, options, std::move(film), control);
  if (job) job->finish(result);
  bar.finish();

  if (result.end == RenderEnd::Interrupted) {
    const int sig = signals.signal();
    const char* name = sig == SIGTERM ? "SIGTERM" : "SIGINT";
    if (!can_checkpoint) {
      std::fprintf(stderr, "radiant: interrupted by %s: nothing written (%s is not an EXR, so it cannot hold a checkpoint)\n",
                   name, out_path.c_str());
    } else {
      write_images(image_of(result.film, result.end, result.stats, true), outputs, options.exposure);
      std::fprintf(stderr,
                   "radiant: interrupted by %s: wrote the checkpoint %s (%llu of %llu samples); continue with: radiant render --resume %s\n",
                   name, out_path.c_str(), static_cast<unsigned long long>(result.film.total_samples()),
                   static_cast<unsigned long long>(uint64_t(result.film.held_count()) * options.spp),
                   out_path.c_str());
    }
    return 128 + sig;
  }
  // A render the clock stopped keeps its state, to be continued, and so does
  // a shard, to be merged; a complete one only when asked to.
  const bool with_state =
      can_checkpoint && (settings.keep_state || result.end == RenderEnd::TimeLimit || !shard.whole());
  write_images(image_of(result.film, result.end, result.stats, with_state), outputs, options.exposure);
  if (stats_out) {
    nlohmann::json figures = stats_json(scene_path, scene, options, result, load_and_build);
    if (job) figures["mpi"] = job->stats_json();
    write_text_output(*stats_out, figures.dump(2) + "\n");
  }
  const RenderStats& stats = result.stats;
  const uint32_t lo = result.film.min_samples(), hi = result.film.max_samples();
  const std::string spp_text = lo == hi ? std::to_string(lo) : std::to_string(lo) + "-" + std::to_string(hi);
  // With the statistics on stdout, this line goes to stderr.
  FILE* summary = stats_out && stats_out->kind == OutputKind::Descriptor && stats_out->fd == 1 ? stderr : stdout;
  std::fprintf(summary, "wrote %s%s%s (%dx%d, %s spp, %.3f s, mean relative stderr %.4g%s)\n", out_path.c_str(),
              preview_path.empty() ? "" : " and ", preview_path.c_str(), scene.camera.width(),
              scene.camera.height(), spp_text.c_str(), stats.seconds, stats.mean_relative_stderr,
              result.end == RenderEnd::TimeLimit ? ", stopped by --time-limit" : "");
  if (stats.nonfinite_samples > 0)
    std::fprintf(stderr, "radiant: warning: %llu non-finite samples were replaced by 0 (header: nonfinite_samples)\n",
                 static_cast<unsigned long long>(stats.nonfinite_samples));
  return 0;
}

// The first argument names the sub-command; its flags are its own.
int run(int argc, char** argv, RenderJob* job) {
  if (argc < 2) throw InputError("missing command (see radiant --help)");
  const std::string command = argv[1];
  const std::vector<std::string> rest(argv + 2, argv + argc);
  if (command == "render") return run_render(rest, job);
  if (command == "--version") {
    std::printf("radiant %s\n", RADIANT_VERSION);
    return 0;
  }
  if (command == "--help" || command == "-h") {
    std::printf("%s\n%s", kRenderUsage, kOtherUsage);
    return 0;
  }
  const CommandFn extra = find_command(command);
  if (extra) return extra(rest);
  throw InputError("unknown command '" + command + "' (see radiant --help)");
}

// Every error is one line on stderr (SPEC.md), whatever the message holds.
void report(const char* what, const char* message) {
  std::string line = message;
  for (char& c : line)
    if (c == '\n' || c == '\r') c = ' ';
  while (!line.empty() && line.back() == ' ') line.pop_back();
  std::fprintf(stderr, "radiant: %s: %s\n", what, line.c_str());
}

}  // namespace

int command_main(int argc, char** argv, RenderJob* job) {
  // Loading a mesh grows vectors of many megabytes (tinyobjloader's), each
  // step a fresh mapping whose pages fault one by one, and a page fault is
  // expensive in a virtual machine. Up to 32 MiB (glibc's largest
  // threshold) a block comes from the heap instead and the heap's top is
  // not trimmed on every free, so a vector that grows reuses pages that
  // have already faulted: 37% fewer faults and ~17% less CPU to load the
  // 250k-triangle box (docs/performance.md). malloc_trim after the load
  // still hands the free memory back.
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  try {
    return run(argc, argv, job);
  } catch (const InputError& e) {
    report("error", e.what());
    return 2;
  } catch (const nlohmann::json::exception& e) {
    // A JSON access no getter guarded: still bad input.
    report("error", e.what());
    return 2;
  } catch (const RenderError& e) {
    report("render failed", e.what());
    return 1;
  } catch (const std::exception& e) {
    report("render failed", e.what());
    return 1;
  }
}

}  // namespace radiant
