// radiant converge SCENE (--reference REF.exr | --analytic) --estimators LIST
//                  --samplers LIST --spp 1,2,4,...,N [--replicates LIST] [--csv OUT.csv] [--json OUT.json]
//                  [--seed N] [--threads N] [--no-shadows] [--resolution W H]
//                  [--reference-spp N] [--quiet]
// For every estimator x sampler (x replicates, for the quasi-random
// samplers), renders the scene at each spp (a fresh
// render each time, same seed) and records the error against the reference
// and the wall time of the rendering alone (not loading or comparing).
#include "tools/commands.h"
#include "tools/image_metrics.h"
#include "tools/cli.h"
#include "io/output_file.h"
#include "io/scene_inputs.h"

#include <radiant/image_io.h>
#include <radiant/render.h>
#include <radiant/scene_file.h>
#include <radiant/scene_loader.h>

#include <cmath>
#include <cstdio>
#include <sstream>
#include <iostream>
#include <optional>

namespace radiant {

namespace {

const char* kConvergeUsage =
    "usage: radiant converge SCENE.json (--reference REF.exr | --analytic) --estimators LIST --samplers LIST\n"
    "                        --spp 1,2,4,...,N [--replicates LIST] [--csv OUT.csv] [--json OUT.json] [--seed N]\n"
    "                        [--threads N] [--no-shadows] [--resolution W H] [--reference-spp N] [--quiet]";

// "1,2,4,...,64" -> 1 2 4 8 16 32 64: "..." continues the doubling from the
// value before it up to the value after it.
// "a,b,c" -> {"a", "b", "c"} (empty items dropped).
std::vector<std::string> split_list(const std::string& list) {
  std::vector<std::string> out;
  std::stringstream ss(list);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

int spp_item(const std::string& v) {
  const std::optional<int> n = CommandLine::to_integer(v, 1, 1 << 24);
  if (!n) throw InputError("expected an integer in [1, 16777216], got '" + v + "'");
  return *n;
}

// "1,2,4,...,64" -> 1 2 4 8 16 32 64: "..." continues the doubling from the
// value before it up to the value after it.
std::vector<int> parse_spp_list(const std::string& list) {
  const std::vector<std::string> items = split_list(list);
  std::vector<int> out;
  for (size_t i = 0; i < items.size(); ++i) {
    if (items[i] == "...") {
      if (out.empty() || i + 1 >= items.size()) throw InputError("'...' needs a value on each side");
      const int last = spp_item(items[i + 1]);
      for (int v = out.back() * 2; v < last; v *= 2) out.push_back(v);
      continue;
    }
    out.push_back(spp_item(items[i]));
  }
  if (out.empty()) throw InputError("empty list");
  for (size_t i = 1; i < out.size(); ++i)
    if (out[i] <= out[i - 1]) throw InputError("the list must increase");
  return out;
}

// "1,4,8" -> the replicate counts, each in [1, kMaxReplicates].
std::vector<int> parse_replicate_list(const std::string& list) {
  std::vector<int> out;
  for (const std::string& r : split_list(list)) {
    int v = 0;
    try {
      v = std::stoi(r);
    } catch (const std::exception&) {
      v = 0;
    }
    if (v < 1 || v > kMaxReplicates) throw InputError("expected a list of integers in [1, 64], got '" + r + "'");
    out.push_back(v);
  }
  if (out.empty()) throw InputError("empty list");
  return out;
}

// Each name of a comma-separated list, checked by `parse`.
template <typename Parse>
std::vector<std::string> checked_list(const std::string& list, Parse parse) {
  std::vector<std::string> out = split_list(list);
  for (const std::string& name : out) parse(name);
  return out;
}

// Least-squares slope of log(y) against log(x) over the points with y > 0.
double log_log_slope(const std::vector<double>& x, const std::vector<double>& y) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    if (!(y[i] > 0.0) || !std::isfinite(y[i])) continue;
    const double lx = std::log(x[i]), ly = std::log(y[i]);
    sx += lx, sy += ly, sxx += lx * lx, sxy += lx * ly;
    ++n;
  }
  if (n < 2) return std::nan("");
  const double den = n * sxx - sx * sx;
  return den != 0.0 ? (n * sxy - sx * sy) / den : std::nan("");
}

nlohmann::json finite_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

struct Row {
  std::string estimator, sampler;
  int replicates;
  int spp;
  double seconds;
  ErrorMetrics overall;
};

}  // namespace

int run_converge(const std::vector<std::string>& argv) {
  CommandLine cli("converge", "converge: ", kConvergeUsage);
  std::string reference_path, csv_path, json_path;
  bool analytic = false, quiet = false, no_shadows = false;
  std::vector<std::string> scene_arg, estimators, samplers;
  std::vector<int> spps, replicate_counts;
  int seed = 0, threads = 0, reference_spp = 64;
  std::optional<std::pair<int, int>> resolution;
  cli.positionals(scene_arg, "SCENE.json", 1);
  cli.text("--reference", reference_path, "REF.exr", "The reference image (or --analytic)");
  cli.flag("--analytic", analytic, "The closed-form reference, unshadowed (or --reference)");
  const auto estimator_list = [](const std::string& v) { return checked_list(v, parse_estimator); };
  const auto sampler_list = [](const std::string& v) { return checked_list(v, parse_sampler_type); };
  std::string est_names, smp_names;
  for (const std::string& n : estimator_names()) est_names += (est_names.empty() ? "" : ",") + n;
  for (const std::string& n : sampler_type_names()) smp_names += (smp_names.empty() ? "" : ",") + n;
  cli.parsed("--estimators", estimators, estimator_list, "LIST of " + est_names, "The estimators to run");
  cli.parsed("--samplers", samplers, sampler_list, "LIST of " + smp_names, "The samplers to run");
  cli.parsed("--spp", spps, parse_spp_list, "LIST like 1,2,4,...,N",
             "Increasing spp, each in [1, 16777216]; ... doubles up to the next");
  cli.parsed("--replicates", replicate_counts, parse_replicate_list, "LIST of INT in [1, 64]",
             "Runs every combination with each replicate count")
      ->default_str("the render block's, else 8");
  cli.text("--csv", csv_path, "OUT.csv", "Writes the table as CSV");
  cli.text("--json", json_path, "OUT.json", "Writes the table and fitted slopes as JSON");
  cli.integer("--seed", seed, 0, 2147483647, "Seed of every render")->default_str("the render block's, else 0");
  cli.integer("--threads", threads, 0, 4096, "Worker threads (0: all cores)")->default_str("0");
  cli.flag("--no-shadows", no_shadows, "No shadow rays");
  cli.integer_pair("--resolution", resolution, 1, 32768, "Overrides camera.resolution")->default_str("the camera's");
  cli.integer("--reference-spp", reference_spp, 1, 1 << 20, "Samples per pixel of a reference rendered here")
      ->default_str("64");
  cli.flag("-q,--quiet", quiet, "No progress lines");
  if (!cli.parse(argv)) return 0;
  const bool seed_given = cli.given("--seed");
  if (scene_arg.empty()) cli.fail("missing SCENE.json (see radiant converge --help)");
  const std::string scene_path = scene_arg.front();
  if (analytic == !reference_path.empty()) cli.fail("give exactly one of --reference REF.exr and --analytic");
  if (estimators.empty()) cli.fail("--estimators: missing (e.g. --estimators cosine,light,mis)");
  if (samplers.empty()) cli.fail("--samplers: missing (e.g. --samplers independent,stratified,sobol)");
  if (spps.empty()) cli.fail("--spp: missing (e.g. --spp 1,2,4,...,256)");
  std::vector<Estimator> est;
  for (const auto& e : estimators) est.push_back(parse_estimator(e));
  std::vector<SamplerType> smp;
  for (const auto& s : samplers) smp.push_back(parse_sampler_type(s));

  // Load once; rendering alone is timed.
  SceneDescription desc = parse_scene_file(scene_path);
  RenderOptions base;
  apply_render_block(desc.render, base);
  if (seed_given) base.seed = seed;
  base.threads = threads;
  base.quiet = true;
  // The analytic reference is unshadowed, so the estimates must be too.
  if (no_shadows || analytic) base.shadows = false;
  Scene scene = build_scene(desc);
  // The outputs, checked before the first render.
  std::vector<NamedPath> inputs = {{"the scene", scene_path}};
  for (const std::string& file : scene_input_files(desc, &scene.input_files))
    inputs.push_back({"a file the scene reads", file});
  if (!reference_path.empty()) inputs.push_back({"--reference", reference_path});
  const std::vector<OutputFile> outputs = prepare_outputs({{"--csv", csv_path}, {"--json", json_path}}, inputs);
  print_warnings(scene);
  if (resolution) {
    CameraDesc c = scene.camera.desc();
    c.width_px = resolution->first;
    c.height_px = resolution->second;
    scene.camera = Camera(c);
  }

  Image reference;
  std::string reference_name = reference_path;
  if (analytic) {
    RenderOptions o = base;
    o.estimator = Estimator::Analytic;
    o.spp = reference_spp;
    o.sampler = SamplerType::Sobol;
    // A seed of its own: with the estimates' seed, a Sobol estimate at the
    // reference's spp would share its camera samples and its pixel-footprint
    // error, and look spuriously exact.
    o.seed = base.seed + 7919;
    reference = render(scene, o, {});
    reference_name = "analytic (" + std::to_string(reference_spp) + " spp footprint)";
  } else {
    reference = read_image(reference_path);
  }

  if (replicate_counts.empty()) replicate_counts.push_back(base.replicates);
  std::vector<Row> rows;
  nlohmann::json summary = nlohmann::json::array();
  for (Estimator e : est) {
    for (SamplerType s : smp) {
     for (int R : replicate_counts) {
      // The independent sampler has no replicates: one row, not one per R.
      if (s == SamplerType::Independent && R != replicate_counts.front()) continue;
      std::vector<double> xs, rmse, rel, secs;
      for (int spp : spps) {
        RenderOptions o = base;
        o.estimator = e;
        o.sampler = s;
        o.replicates = R;
        o.spp = spp;
        RenderStats stats;
        const Image image = render(scene, o, {}, &stats);
        const ImageErrors err = compare_images(image, reference, "render", reference_name);
        rows.push_back({to_string(e), to_string(s), effective_replicates(s, R), spp, stats.seconds, err.overall});
        xs.push_back(spp);
        rmse.push_back(err.overall.rmse);
        rel.push_back(err.overall.rel_mse);
        secs.push_back(stats.seconds);
        if (!quiet) {
          std::printf("%-10s %-11s R %2d %7d spp  %9.4f s  RMSE %.5g  relMSE %.5g\n", to_string(e).c_str(),
                      to_string(s).c_str(), effective_replicates(s, R), spp, stats.seconds, err.overall.rmse,
                      err.overall.rel_mse);
          std::fflush(stdout);
        }
      }
      // Slopes over all points and over the upper half (the asymptotic regime).
      const size_t half = xs.size() / 2;
      const std::vector<double> xt(xs.begin() + half, xs.end()), rt(rmse.begin() + half, rmse.end()),
          lt(rel.begin() + half, rel.end());
      summary.push_back({{"estimator", to_string(e)},
                         {"sampler", to_string(s)},
                         {"replicates", effective_replicates(s, R)},
                         {"spp", xs},
                         {"seconds", secs},
                         {"rmse", rmse},
                         {"rel_mse", rel},
                         {"slope_rmse", finite_or_null(log_log_slope(xs, rmse))},
                         {"slope_rel_mse", finite_or_null(log_log_slope(xs, rel))},
                         {"slope_rmse_upper_half", finite_or_null(log_log_slope(xt, rt))},
                         {"slope_rel_mse_upper_half", finite_or_null(log_log_slope(xt, lt))}});
      if (!quiet) {
        std::printf("%-10s %-11s R %2d slope of log RMSE against log spp: %.3f (upper half %.3f)\n",
                    to_string(e).c_str(), to_string(s).c_str(), effective_replicates(s, R), log_log_slope(xs, rmse),
                    log_log_slope(xt, rt));
      }
     }
    }
  }

  if (!csv_path.empty()) {
    std::ostringstream csv;
    csv << "scene,estimator,sampler,spp,seconds,rmse,rel_mse,mse,mae,max,nonfinite,replicates\n";
    csv.precision(9);
    for (const Row& r : rows) {
      csv << scene_path << "," << r.estimator << "," << r.sampler << "," << r.spp << "," << r.seconds << ","
          << r.overall.rmse << "," << r.overall.rel_mse << "," << r.overall.mse << "," << r.overall.mae << ","
          << r.overall.max_error << "," << r.overall.nonfinite << "," << r.replicates << "\n";
    }
    write_text_output(outputs[0], csv.str());
  }
  if (!json_path.empty()) {
    const nlohmann::json out = {{"scene", scene_path},
                                {"reference", reference_name},
                                {"shadows", base.shadows},
                                {"seed", base.seed},
                                {"width", scene.camera.width()},
                                {"height", scene.camera.height()},
                                {"combinations", summary}};
    write_text_output(outputs[1], out.dump(2) + "\n");
  }
  return 0;
}

}  // namespace radiant
