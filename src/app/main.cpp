// radiant's command line (SPEC.md): argument parsing, the top-level catch and
// the exit codes (0 success, 1 render failure, 2 bad input or usage).
#include <radiant/error.h>
#include <radiant/image_io.h>
#include <radiant/render.h>
#include <radiant/scene_file.h>

#include <malloc.h>
#include <sys/resource.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <thread>
#include <string>
#include <vector>

#include "tools/commands.h"

namespace radiant {
namespace {

const char* kUsage =
    "usage: radiant render SCENE.json [-o OUT] [--preview PNG] [--spp N] [--estimator E]\n"
    "                      [--sampler S] [--seed N] [--threads N] [--no-shadows] [--shading M]\n"
    "                      [--light-selection all|uniform|power] [--light-samples N] [--bsdf-samples N]\n"
    "                      [--resolution W H] [--aov LIST] [--exposure STOPS] [--stats-json FILE]\n"
    "                      [--quiet]\n"
    "       radiant compare|converge|lobe ...   (see docs/)\n"
    "       radiant --help | --version\n";

// Reads the value after a flag.
class Args {
 public:
  Args(int argc, char** argv) : m_args(argv + 1, argv + argc) {}
  bool done() const { return m_pos >= m_args.size(); }
  std::string next() { return m_args[m_pos++]; }
  std::string value(const std::string& flag) {
    if (done()) throw InputError(flag + ": missing value");
    return next();
  }
  int integer(const std::string& flag, int lo, int hi) {
    const std::string v = value(flag);
    try {
      size_t used = 0;
      const long long n = std::stoll(v, &used);
      if (used != v.size() || n < lo || n > hi) throw std::out_of_range(v);
      return static_cast<int>(n);
    } catch (const std::exception&) {
      throw InputError(flag + ": expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                       "], got '" + v + "'");
    }
  }
  // The value after `flag` parsed by `parse` (parse_estimator, ...), with
  // the flag named in the error.
  template <typename Parse>
  auto named(const std::string& flag, Parse parse) {
    const std::string v = value(flag);
    try {
      return parse(v);
    } catch (const InputError& e) {
      throw InputError(flag + ": " + e.what());
    }
  }
  float number(const std::string& flag) {
    const std::string v = value(flag);
    try {
      size_t used = 0;
      const float x = std::stof(v, &used);
      if (used != v.size() || !std::isfinite(x)) throw std::out_of_range(v);
      return x;
    } catch (const std::exception&) {
      throw InputError(flag + ": expected a number, got '" + v + "'");
    }
  }

 private:
  std::vector<std::string> m_args;
  size_t m_pos = 0;
};

// A one-line progress bar with samples/s and time left, on a terminal only.
class ProgressBar {
 public:
  ProgressBar(bool enabled, uint64_t total_samples)
      : m_enabled(enabled && ::isatty(STDERR_FILENO)), m_total(total_samples), m_start(clock::now()) {}
  void update(double fraction) {
    if (!m_enabled) return;
    const double elapsed = std::chrono::duration<double>(clock::now() - m_start).count();
    // Only renders longer than half a second get a bar; redraw at most 10
    // times a second, and always at the end once it is shown.
    if (!m_drawn && elapsed < 0.5) return;
    if (m_drawn && fraction < 1.0 && elapsed - m_last_draw < 0.1) return;
    m_last_draw = elapsed;
    const int width = 30, filled = static_cast<int>(fraction * width);
    const double rate = elapsed > 0 ? fraction * double(m_total) / elapsed : 0.0;
    const double left = fraction > 0 ? elapsed * (1.0 - fraction) / fraction : 0.0;
    std::fprintf(stderr, "\r[%s%s] %5.1f%%  %.3g samples/s  %.0fs left ", std::string(filled, '#').c_str(),
                 std::string(width - filled, '.').c_str(), 100.0 * fraction, rate, left);
    m_drawn = true;
  }
  // Ends the bar's line, so that what follows starts on a line of its own.
  void finish() {
    if (m_drawn) std::fprintf(stderr, "\n");
    m_drawn = false;
  }
  ~ProgressBar() { finish(); }

 private:
  using clock = std::chrono::steady_clock;
  bool m_enabled;
  uint64_t m_total;
  clock::time_point m_start;
  bool m_drawn = false;
  double m_last_draw = 0.0;
};

std::string replace_extension(const std::string& path, const std::string& ext) {
  return std::filesystem::path(path).replace_extension(ext).string();
}

// Peak resident memory of this process so far, in bytes.
uint64_t peak_rss_bytes() {
  rusage usage{};
  if (getrusage(RUSAGE_SELF, &usage) != 0) return 0;
  return uint64_t(usage.ru_maxrss) * 1024u;  // Linux reports KiB
}

void check_stats_path(const std::string& path) {
  std::error_code ec;
  const std::filesystem::path p(path);
  const std::filesystem::path dir = p.parent_path().empty() ? std::filesystem::path(".") : p.parent_path();
  if (!std::filesystem::is_directory(dir, ec))
    throw InputError("--stats-json: " + path + ": directory " + dir.string() + " does not exist");
  if (std::filesystem::is_directory(p, ec)) throw InputError("--stats-json: " + path + ": is a directory");
}

// Written under a temporary name and renamed, like the images.
void write_stats(const std::string& path, const nlohmann::json& stats) {
  const std::string tmp = path + ".radiant-" + std::to_string(getpid()) + ".tmp";
  {
    std::ofstream out(tmp);
    out << stats.dump(2) << "\n";
    if (!out) {
      std::remove(tmp.c_str());
      throw RenderError(path + ": cannot write");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw RenderError(path + ": cannot write: " + ec.message());
  }
}

int run_render(Args& args) {
  std::string scene_path, out_path, preview_path, stats_path;
  RenderOptions flags;
  // Flags override the scene's render block, so remember which were given.
  struct Given {
    bool spp = false, estimator = false, sampler = false, seed = false, shadows = false, shading = false,
         selection = false, light_samples = false, bsdf_samples = false, exposure = false;
  } given;
  std::vector<std::string> aovs;
  while (!args.done()) {
    const std::string a = args.next();
    if (a == "-o" || a == "--output") {
      out_path = args.value(a);
    } else if (a == "--preview") {
      preview_path = args.value(a);
    } else if (a == "--stats-json") {
      stats_path = args.value(a);
    } else if (a == "--spp") {
      flags.spp = args.integer(a, 1, 1 << 24);
      given.spp = true;
    } else if (a == "--estimator") {
      flags.estimator = args.named(a, parse_estimator);
      given.estimator = true;
    } else if (a == "--sampler") {
      flags.sampler = args.named(a, parse_sampler_type);
      given.sampler = true;
    } else if (a == "--seed") {
      flags.seed = static_cast<uint64_t>(args.integer(a, 0, 2147483647));
      given.seed = true;
    } else if (a == "--threads") {
      flags.threads = args.integer(a, 0, 4096);
    } else if (a == "--no-shadows") {
      flags.shadows = false;
      given.shadows = true;
    } else if (a == "--shading") {
      flags.shading = args.named(a, parse_shading_mode);
      given.shading = true;
    } else if (a == "--light-selection") {
      flags.light_selection = args.named(a, parse_light_selection);
      given.selection = true;
    } else if (a == "--light-samples") {
      flags.light_samples = args.integer(a, 0, 4096);
      given.light_samples = true;
    } else if (a == "--bsdf-samples") {
      flags.bsdf_samples = args.integer(a, 0, 4096);
      given.bsdf_samples = true;
    } else if (a == "--resolution") {
      const int w = args.integer(a, 1, 32768), h = args.integer(a, 1, 32768);
      flags.resolution = std::make_pair(w, h);
    } else if (a == "--aov") {
      aovs = parse_aov_list(args.value(a));
    } else if (a == "--exposure") {
      flags.exposure = args.number(a);
      given.exposure = true;
    } else if (a == "--help" || a == "-h") {
      std::printf("%s", kUsage);
      return 0;
    } else if (a == "--quiet" || a == "-q") {
      flags.quiet = true;
    } else if (!a.empty() && a[0] == '-') {
      throw InputError("unknown option '" + a + "' (see radiant --help)");
    } else if (scene_path.empty()) {
      scene_path = a;
    } else {
      throw InputError("unexpected argument '" + a + "'");
    }
  }
  if (scene_path.empty()) throw InputError("render: missing SCENE.json (see radiant --help)");
  if (out_path.empty()) out_path = replace_extension(scene_path, ".exr");
  if (!preview_path.empty() && preview_path == out_path) throw InputError("--preview: same file as -o");

  // Load the scene and merge its render block with the flags.
  const auto load_start = std::chrono::steady_clock::now();
  SceneDescription desc = parse_scene_file(scene_path);
  // Fail before rendering, not after, when an output cannot be written.
  check_output_path(out_path, "-o");
  if (!preview_path.empty()) check_output_path(preview_path, "--preview");
  if (!stats_path.empty()) check_stats_path(stats_path);
  RenderOptions options;
  apply_render_block(desc.render, options);
  if (given.spp) options.spp = flags.spp;
  if (given.estimator) options.estimator = flags.estimator;
  if (given.sampler) options.sampler = flags.sampler;
  if (given.seed) options.seed = flags.seed;
  if (given.shadows) options.shadows = flags.shadows;
  if (given.shading) options.shading = flags.shading;
  if (given.selection) options.light_selection = flags.light_selection;
  if (given.light_samples) options.light_samples = flags.light_samples;
  if (given.bsdf_samples) options.bsdf_samples = flags.bsdf_samples;
  if (given.exposure) options.exposure = flags.exposure;
  options.threads = flags.threads;
  options.quiet = flags.quiet;
  options.resolution = flags.resolution;
  Scene scene = build_scene(desc);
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

  ProgressBar bar(!options.quiet, uint64_t(scene.camera.width()) * scene.camera.height() * options.spp);
  RenderStats stats;
  Image image = render(scene, options, aovs, &stats, [&bar](double f) { bar.update(f); });
  bar.finish();
  std::vector<std::string> outputs = {out_path};
  if (!preview_path.empty()) outputs.push_back(preview_path);
  write_images(image, outputs, options.exposure);
  std::printf("wrote %s%s%s (%dx%d, %d spp, %.3f s, mean relative stderr %.4g)\n", out_path.c_str(),
              preview_path.empty() ? "" : " and ", preview_path.c_str(), scene.camera.width(),
              scene.camera.height(), options.spp, stats.seconds, stats.mean_relative_stderr);
  if (!stats_path.empty()) {
    // What the performance benchmarks read (docs/performance.md).
    size_t triangles = 0;
    for (const auto& mesh : scene.meshes) triangles += mesh->triangle_count();
    const double bvh = scene.accel().build_seconds();
    const double per_s = stats.seconds > 0.0 ? 1.0 / stats.seconds : 0.0;
    const unsigned threads =
        options.threads > 0 ? unsigned(options.threads) : std::max(1u, std::thread::hardware_concurrency());
    nlohmann::json j = {
        {"scene", scene_path},
        {"width", scene.camera.width()},
        {"height", scene.camera.height()},
        {"spp", options.spp},
        {"estimator", to_string(options.estimator)},
        {"sampler", to_string(options.sampler)},
        {"threads", threads},
        {"triangles", triangles},
        {"load_seconds", std::max(0.0, load_and_build - bvh)},
        {"bvh_build_seconds", bvh},
        {"render_seconds", stats.seconds},
        {"camera_samples", stats.camera_samples},
        {"samples_per_second", double(stats.camera_samples) * per_s},
        {"rays", {{"camera", stats.camera_rays}, {"shadow", stats.shadow_rays}, {"bsdf", stats.bsdf_rays},
                  {"total", stats.rays()}}},
        {"rays_per_second", double(stats.rays()) * per_s},
        {"mean_relative_stderr", stats.mean_relative_stderr},
        {"peak_rss_bytes", peak_rss_bytes()},
    };
    write_stats(stats_path, j);
  }
  return 0;
}

int run(int argc, char** argv) {
  Args args(argc, argv);
  if (args.done()) throw InputError("missing command (see radiant --help)");
  const std::string command = args.next();
  if (command == "render") return run_render(args);
  if (command == "--version") {
    std::printf("radiant %s\n", RADIANT_VERSION);
    return 0;
  }
  if (command == "--help" || command == "-h") {
    std::printf("%s", kUsage);
    return 0;
  }
  const CommandFn extra = find_command(command);
  if (extra) {
    std::vector<std::string> rest;
    while (!args.done()) rest.push_back(args.next());
    return extra(rest);
  }
  throw InputError("unknown command '" + command + "' (see radiant --help)");
}

}  // namespace
}  // namespace radiant

// Every error is one line on stderr (SPEC.md), whatever the message holds.
static void report(const char* what, const char* message) {
  std::string line = message;
  for (char& c : line)
    if (c == '\n' || c == '\r') c = ' ';
  while (!line.empty() && line.back() == ' ') line.pop_back();
  std::fprintf(stderr, "radiant: %s: %s\n", what, line.c_str());
}

int main(int argc, char** argv) {
  try {
    return radiant::run(argc, argv);
  } catch (const radiant::InputError& e) {
    report("error", e.what());
    return 2;
  } catch (const nlohmann::json::exception& e) {
    // A JSON access no getter guarded: still bad input.
    report("error", e.what());
    return 2;
  } catch (const radiant::RenderError& e) {
    report("render failed", e.what());
    return 1;
  } catch (const std::exception& e) {
    report("render failed", e.what());
    return 1;
  }
}
