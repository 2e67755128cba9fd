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
#include "tools/tool_args.h"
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
std::vector<int> parse_spp_list(const ToolArgs& args, const std::string& list) {
  const std::vector<std::string> items = ToolArgs::split_list(list);
  std::vector<int> out;
  for (size_t i = 0; i < items.size(); ++i) {
    if (items[i] == "...") {
      if (out.empty() || i + 1 >= items.size()) args.fail("--spp: '...' needs a value on each side");
      const int last = args.parse_integer("--spp", items[i + 1], 1, 1 << 24);
      for (int v = out.back() * 2; v < last; v *= 2) out.push_back(v);
      continue;
    }
    out.push_back(args.parse_integer("--spp", items[i], 1, 1 << 24));
  }
  if (out.empty()) args.fail("--spp: empty list");
  for (size_t i = 1; i < out.size(); ++i)
    if (out[i] <= out[i - 1]) args.fail("--spp: the list must increase");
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
  ToolArgs args("converge", argv);
  std::string scene_path, reference_path, csv_path, json_path;
  bool analytic = false, quiet = false, no_shadows = false, seed_given = false;
  std::vector<std::string> estimators, samplers;
  std::vector<int> spps, replicate_counts;
  uint64_t seed = 0;
  int threads = 0, reference_spp = 64;
  std::optional<std::pair<int, int>> resolution;
  while (!args.done()) {
    const std::string a = args.next();
    if (a == "--reference") reference_path = args.value(a);
    else if (a == "--analytic") analytic = true;
    else if (a == "--estimators") estimators = ToolArgs::split_list(args.value(a));
    else if (a == "--samplers") samplers = ToolArgs::split_list(args.value(a));
    else if (a == "--spp") spps = parse_spp_list(args, args.value(a));
    else if (a == "--replicates") {
      for (const std::string& r : ToolArgs::split_list(args.value(a))) {
        try {
          const int v = std::stoi(r);
          if (v < 1 || v > kMaxReplicates) throw std::out_of_range(r);
          replicate_counts.push_back(v);
        } catch (const std::exception&) {
          args.fail("--replicates: expected a list of integers in [1, 64], got '" + r + "'");
        }
      }
    }
    else if (a == "--csv") csv_path = args.value(a);
    else if (a == "--json") json_path = args.value(a);
    else if (a == "--seed") seed = uint64_t(args.integer(a, 0, 2147483647)), seed_given = true;
    else if (a == "--threads") threads = args.integer(a, 0, 4096);
    else if (a == "--no-shadows") no_shadows = true;
    else if (a == "--reference-spp") reference_spp = args.integer(a, 1, 1 << 20);
    else if (a == "--resolution") {
      const int w = args.integer(a, 1, 32768), h = args.integer(a, 1, 32768);
      resolution = std::make_pair(w, h);
    } else if (a == "--quiet" || a == "-q") quiet = true;
    else if (a == "--help" || a == "-h") {
      std::printf("%s\n", kConvergeUsage);
      return 0;
    } else if (!a.empty() && a[0] == '-') args.fail("unknown option '" + a + "'\n" + kConvergeUsage);
    else if (scene_path.empty()) scene_path = a;
    else args.fail("unexpected argument '" + a + "'");
  }
  if (scene_path.empty()) args.fail(std::string("missing SCENE.json\n") + kConvergeUsage);
  if (analytic == !reference_path.empty()) args.fail("give exactly one of --reference REF.exr and --analytic");
  if (estimators.empty()) args.fail("--estimators: missing (e.g. --estimators cosine,light,mis)");
  if (samplers.empty()) args.fail("--samplers: missing (e.g. --samplers independent,stratified,sobol)");
  if (spps.empty()) args.fail("--spp: missing (e.g. --spp 1,2,4,...,256)");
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
  for (const std::string& file : scene_input_files(desc)) inputs.push_back({"a file the scene reads", file});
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
