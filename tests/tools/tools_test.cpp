// The sub-commands compare, converge and lobe, run as a user runs them (the
// radiant binary), plus the metric functions directly.
#include "tools/image_metrics.h"

#include <radiant/error.h>
#include <radiant/image_io.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <sys/wait.h>
#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace radiant {
namespace {

namespace fs = std::filesystem;

fs::path temp_dir() {
  const fs::path d = fs::temp_directory_path() / ("radiant_tools_test_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

// Runs radiant with the arguments; returns the exit status, stdout in *out.
int run(const std::string& args, std::string* out = nullptr) {
  const fs::path log = temp_dir() / "stdout.txt";
  const std::string cmd = std::string(RADIANT_BINARY) + " " + args + " > " + log.string() + " 2>&1";
  const int status = std::system(cmd.c_str());
  if (out) {
    std::ifstream f(log);
    std::stringstream ss;
    ss << f.rdbuf();
    *out = ss.str();
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

Image constant_image(int w, int h, float v) {
  Image im(w, h, {"R", "G", "B"});
  for (auto& p : im.planes) std::fill(p.begin(), p.end(), v);
  return im;
}

const char* kScene = R"({
  "camera": {"position": [0, 1.5, 3], "look_at": [0, 0, 0], "resolution": [24, 16]},
  "materials": {"w": {"type": "lambert", "albedo": 0.8}},
  "shapes": [{"type": "quad", "corner": [-2, 0, -2], "edge_u": [0, 0, 4], "edge_v": [4, 0, 0], "material": "w"}],
  "lights": [{"type": "quad", "corner": [-0.5, 1.5, -0.5], "edge_u": [1, 0, 0], "edge_v": [0, 0, 1], "radiance": 5}]
})";

fs::path write_scene() {
  const fs::path p = temp_dir() / "scene.json";
  std::ofstream(p) << kScene;
  return p;
}

TEST(CompareMetrics, KnownDifferences) {
  Image a = constant_image(4, 2, 1.0f), b = constant_image(4, 2, 1.0f);
  a.at(0, 0, 0) = 3.0f;  // one R value off by 2
  const ImageErrors e = compare_images(a, b, "a", "b");
  EXPECT_DOUBLE_EQ(e.channel[0].mse, 4.0 / 8);
  EXPECT_DOUBLE_EQ(e.channel[0].mae, 2.0 / 8);
  EXPECT_DOUBLE_EQ(e.channel[0].max_error, 2.0);
  EXPECT_NEAR(e.channel[0].rel_mse, 4.0 / (1.0 + 1e-2) / 8, 1e-12);
  EXPECT_DOUBLE_EQ(e.channel[1].mse, 0.0);
  EXPECT_DOUBLE_EQ(e.overall.mse, 4.0 / 24);
  EXPECT_DOUBLE_EQ(e.overall.rmse, std::sqrt(4.0 / 24));
  EXPECT_THROW(compare_images(a, constant_image(3, 2, 1.0f), "a", "b"), InputError);
}

TEST(CompareMetrics, ZTestCountsBeyondZSigma) {
  Image a = constant_image(10, 10, 1.0f), b(10, 10, {"R", "G", "B", "stderr.R", "stderr.G", "stderr.B"});
  for (int c = 0; c < 3; ++c) std::fill(b.planes[c].begin(), b.planes[c].end(), 1.0f);
  for (int c = 3; c < 6; ++c) std::fill(b.planes[c].begin(), b.planes[c].end(), 0.1f);
  a.at(0, 0, 0) = 1.31f;  // 3.1 sigma: beyond
  a.at(1, 0, 0) = 1.29f;  // 2.9 sigma: within
  const ZTestResult z = z_test(a, b, 3.0, "b");
  EXPECT_EQ(z.tested, 300u);
  EXPECT_EQ(z.beyond, 1u);
  EXPECT_NEAR(z.expected, 0.0026998, 1e-6);
  EXPECT_THROW(z_test(a, constant_image(10, 10, 1.0f), 3.0, "b"), InputError);
}

TEST(CompareMetrics, ZTestExpectsStudentTailsForReplicatesAndSkipsUnknownErrors) {
  // Values from scipy.stats.t.sf: 2 P(T_7 > 3) = 0.0199421, 2 P(T_3 > 3) =
  // 0.0576689, 2 P(T_7 > 2.364624) = 0.05.
  EXPECT_NEAR(student_two_sided_tail(3.0, 7.0), 0.0199421, 2e-6);
  EXPECT_NEAR(student_two_sided_tail(3.0, 3.0), 0.0576689, 2e-6);
  EXPECT_NEAR(student_two_sided_tail(2.364624, 7.0), 0.05, 2e-6);
  EXPECT_NEAR(student_two_sided_tail(3.0, INFINITY), 0.0026998, 1e-6);
  Image a = constant_image(10, 10, 1.0f), b(10, 10, {"R", "G", "B", "stderr.R", "stderr.G", "stderr.B"});
  for (int c = 0; c < 3; ++c) std::fill(b.planes[c].begin(), b.planes[c].end(), 1.0f);
  for (int c = 3; c < 6; ++c) std::fill(b.planes[c].begin(), b.planes[c].end(), 0.1f);
  b.metadata["replicates"] = "8";
  b.at(3, 4, 0) = -1.0f;  // unknown: one pixel channel left out
  a.at(0, 4, 0) = 1.5f;   // beyond, but its stderr is unknown
  ZTestResult z = z_test(a, b, 3.0, "b");
  EXPECT_EQ(z.tested, 299u);
  EXPECT_EQ(z.unknown, 1u);
  EXPECT_EQ(z.beyond, 0u);
  EXPECT_NEAR(z.expected, 0.0199421, 2e-6);
  // Both images with 8 replicates and equal stderr: Welch-Satterthwaite
  // gives 14 degrees of freedom.
  Image c = b;
  z = z_test(c, b, 3.0, "b");
  EXPECT_NEAR(z.expected, student_two_sided_tail(3.0, 14.0), 1e-9);
  EXPECT_GT(z.expected, 0.0027);
}

TEST(CompareCommand, TextJsonHeatmapAndErrors) {
  const fs::path d = temp_dir();
  const fs::path scene = write_scene();
  ASSERT_EQ(run("render " + scene.string() + " -o " + (d / "a.exr").string() + " --spp 4 --aov stderr --quiet"), 0);
  ASSERT_EQ(run("render " + scene.string() + " -o " + (d / "b.exr").string() +
                " --spp 64 --seed 5 --sampler independent --aov stderr --quiet"), 0);
  std::string out;
  // Identical images: every metric zero.
  ASSERT_EQ(run("compare " + (d / "a.exr").string() + " " + (d / "a.exr").string() + " --json", &out), 0) << out;
  const auto j = nlohmann::json::parse(out);
  EXPECT_EQ(j["errors"]["overall"]["mse"].get<double>(), 0.0);
  // Two independent renders of the same scene: the z-test finds roughly the
  // chance fraction, which the Student tails of the replicates' degrees of
  // freedom predict (a: 4 spp, so 4 of its 8 replicates hold a sample: 3).
  ASSERT_EQ(run("compare " + (d / "a.exr").string() + " " + (d / "b.exr").string() + " --json --z-test", &out), 0)
      << out;
  const auto k4 = nlohmann::json::parse(out);
  // Welch-Satterthwaite mixes in b's many samples: between the tails of 7
  // degrees of freedom (0.020, R = 8 taken at face value) and of 3 (0.058).
  const double expected4 = k4["z_test"]["expected_fraction"].get<double>();
  EXPECT_GT(expected4, 0.03) << out;
  EXPECT_LE(expected4, 0.0577) << out;
  EXPECT_LT(k4["z_test"]["fraction_beyond"].get<double>(), 2.0 * expected4) << out;
  ASSERT_EQ(run("render " + scene.string() + " -o " + (d / "a.exr").string() + " --spp 16 --aov stderr --quiet"), 0);
  ASSERT_EQ(run("compare " + (d / "a.exr").string() + " " + (d / "b.exr").string() + " --json --z-test --heatmap " +
                (d / "h.png").string(), &out), 0) << out;
  const auto k = nlohmann::json::parse(out);
  EXPECT_GT(k["errors"]["overall"]["rmse"].get<double>(), 0.0);
  EXPECT_LT(k["z_test"]["fraction_beyond"].get<double>(), 0.05);
  const Image heat = read_image((d / "h.png").string());
  EXPECT_GT(heat.width, 24);  // the map plus its colour bar
  // Text output names the metrics.
  ASSERT_EQ(run("compare " + (d / "a.exr").string() + " " + (d / "b.exr").string(), &out), 0);
  EXPECT_NE(out.find("relMSE"), std::string::npos);
  // Missing file and mismatched sizes are bad input: exit 2.
  EXPECT_EQ(run("compare " + (d / "a.exr").string() + " " + (d / "missing.exr").string()), 2);
  write_image(constant_image(5, 5, 0.5f), (d / "small.exr").string());
  EXPECT_EQ(run("compare " + (d / "a.exr").string() + " " + (d / "small.exr").string(), &out), 2);
  EXPECT_NE(out.find("sizes must match"), std::string::npos) << out;
}

TEST(ConvergeCommand, WritesCsvAndSlopes) {
  const fs::path d = temp_dir();
  const fs::path scene = write_scene();
  std::string out;
  ASSERT_EQ(run("converge " + scene.string() + " --analytic --estimators light --samplers independent,sobol --spp 1,2,...,32 "
                "--csv " + (d / "c.csv").string() + " --json " + (d / "c.json").string() + " --quiet", &out), 0)
      << out;
  std::ifstream csv(d / "c.csv");
  std::string line;
  int lines = 0;
  while (std::getline(csv, line)) ++lines;
  EXPECT_EQ(lines, 1 + 2 * 6);
  std::ifstream js(d / "c.json");
  const auto j = nlohmann::json::parse(js);
  ASSERT_EQ(j["combinations"].size(), 2u);
  // Independent samples converge at spp^-0.5 (loose bounds: 6 points).
  const double slope_independent = j["combinations"][0]["slope_rmse"].get<double>();
  EXPECT_GT(slope_independent, -0.75);
  EXPECT_LT(slope_independent, -0.3);
  // Sobol on this smooth unshadowed case is clearly faster.
  EXPECT_LT(j["combinations"][1]["slope_rmse"].get<double>(), slope_independent - 0.15);
  EXPECT_EQ(run("converge " + scene.string() + " --estimators light --samplers sobol --spp 1,2"), 2);
}

TEST(LobeCommand, WritesSvgAndPng) {
  const fs::path d = temp_dir();
  ASSERT_EQ(run("lobe --material '{\"type\": \"phong\", \"exponent\": 20}' --theta 30 -o " + (d / "l.svg").string()), 0);
  std::ifstream f(d / "l.svg");
  std::stringstream ss;
  ss << f.rdbuf();
  EXPECT_NE(ss.str().find("<polyline"), std::string::npos);
  ASSERT_EQ(run("lobe --material lambert --theta 30 -o " + (d / "l.png").string()), 0);
  EXPECT_GT(read_image((d / "l.png").string()).width, 0);
  EXPECT_EQ(run("lobe --material nonsense --theta 30 -o " + (d / "x.png").string()), 2);
  EXPECT_EQ(run("lobe --material lambert --theta 95 -o " + (d / "x.png").string()), 2);
}

}  // namespace
}  // namespace radiant
