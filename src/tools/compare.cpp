// radiant compare A.exr B.exr [--json] [--heatmap OUT.png] [--heatmap-metric abs|rel]
//                 [--heatmap-max V] [--z-test] [--z Z]
// Error metrics of A (the image under test) against B (the reference).
#include "tools/commands.h"
#include "tools/image_metrics.h"
#include "tools/cli.h"

#include <radiant/image_io.h>

#include "io/output_file.h"

#include <cstdio>
#include <optional>
#include <iostream>

namespace radiant {

namespace {

const char* kCompareUsage =
    "usage: radiant compare A.exr B.exr [--json] [--heatmap OUT.png] [--heatmap-metric abs|rel]\n"
    "                       [--heatmap-max V] [--z-test] [--z Z]";

void print_row(const char* name, const ErrorMetrics& m) {
  std::printf("%-8s %12.6g %12.6g %12.6g %12.6g %12.6g\n", name, m.mse, m.rmse, m.rel_mse, m.mae, m.max_error);
}

}  // namespace

int run_compare(const std::vector<std::string>& argv) {
  CommandLine cli("compare", "compare: ", kCompareUsage);
  std::vector<std::string> files;
  bool json = false, ztest = false;
  double z = 3.0;
  std::string heatmap;
  HeatmapMetric metric = HeatmapMetric::Absolute;
  float heatmap_max = 0.0f;
  cli.positionals(files, "A.exr B.exr", 2);
  cli.flag("--json", json, "Prints the metrics as JSON");
  cli.text("--heatmap", heatmap, "OUT.png", "Writes the per-pixel error as a colour map");
  cli.parsed(
         "--heatmap-metric", metric,
         [](const std::string& m) {
           if (m == "abs") return HeatmapMetric::Absolute;
           if (m == "rel") return HeatmapMetric::Relative;
           throw InputError("expected abs or rel, got '" + m + "'");
         },
         "abs|rel", "The heatmap's error: absolute or relative")
      ->default_str("abs");
  cli.number<double>("--heatmap-max", heatmap_max, "The error shown at full scale (0: the image's largest)")
      ->default_str("0");
  cli.flag("--z-test", ztest, "Tests A against B pixel by pixel with their stderr AOVs");
  cli.number<double>("--z", z, "The z-test's threshold (implies --z-test)",
                     [](double v) { return v > 0.0 ? "" : "must be positive"; })
      ->type_name("Z > 0")
      ->default_str("3");
  if (!cli.parse(argv)) return 0;
  if (cli.given("--z")) ztest = true;
  if (files.size() != 2) cli.fail("expected two images A and B (see radiant compare --help)");

  if (!heatmap.empty()) check_output_path(heatmap, "--heatmap");
  prepare_outputs({{"--heatmap", heatmap}}, {{"image A", files[0]}, {"image B", files[1]}});
  const Image a = read_image(files[0]), b = read_image(files[1]);
  const ImageErrors errors = compare_images(a, b, files[0], files[1]);
  std::optional<ZTestResult> zr;
  if (ztest) zr = z_test(a, b, z, files[1]);
  if (!heatmap.empty()) write_image(error_heatmap(a, b, metric, heatmap_max), heatmap);

  if (json) {
    nlohmann::json out = {{"a", files[0]}, {"b", files[1]}, {"width", a.width}, {"height", a.height},
                          {"errors", to_json(errors)}};
    out["bias"] = to_json(image_bias(a, b));
    out["metadata_a"] = a.metadata;
    out["metadata_b"] = b.metadata;
    if (zr) out["z_test"] = to_json(*zr);
    if (!heatmap.empty()) out["heatmap"] = heatmap;
    std::cout << out.dump(2) << "\n";
    return 0;
  }
  std::printf("%s against %s (%dx%d)\n", files[0].c_str(), files[1].c_str(), a.width, a.height);
  std::printf("%-8s %12s %12s %12s %12s %12s\n", "channel", "MSE", "RMSE", "relMSE", "MAE", "max");
  print_row("R", errors.channel[0]);
  print_row("G", errors.channel[1]);
  print_row("B", errors.channel[2]);
  print_row("overall", errors.overall);
  const BiasResult bias = image_bias(a, b);
  std::printf("image mean %.6g against %.6g: relative bias %+.4g", bias.mean_a, bias.mean_b, bias.relative);
  if (bias.stderr_ > 0.0) std::printf(" (z = %+.3g from the stderr AOVs)", bias.z);
  std::printf("\n");
  if (errors.overall.nonfinite) std::printf("non-finite values in %s: %zu\n", files[0].c_str(), errors.overall.nonfinite);
  if (zr) {
    std::printf("z-test (z = %g, sigma = %s): %.4g%% of %zu pixel channels beyond z sigma; expected by chance %.4g%%\n",
                zr->z, sigma_description(*zr).c_str(), 100.0 * zr->fraction, zr->tested,
                100.0 * zr->expected);
    if (zr->zero_sigma_differ) std::printf("  %zu pixel channels differ where sigma = 0\n", zr->zero_sigma_differ);
    if (zr->unknown) std::printf("  %zu pixel channels not tested: stderr unknown (fewer than 2 samples)\n", zr->unknown);
  }
  if (!heatmap.empty()) std::printf("wrote %s\n", heatmap.c_str());
  return 0;
}

}  // namespace radiant
