// `radiant render --stats-json FILE` (docs/command_line.md): the figures the
// performance benchmarks read, consistent with the render they describe, and
// the usual refusal (exit 2, nothing written) for a path that cannot be
// written.
#include "app/binary_runner.h"

#include <radiant/image_io.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>

namespace radiant::test {
namespace {

// Every camera ray hits the floor under one quad light and a point light:
// with the light estimator each sample casts one shadow ray per light.
constexpr const char* kScene = R"({
  "camera": {"position": [0, 3, 0.01], "look_at": [0, 0, 0], "fov_y": 30, "resolution": [8, 6]},
  "materials": {"m": {"type": "lambert", "albedo": 0.5}},
  "shapes": [{"type": "quad", "corner": [-5, 0, -5], "edge_u": [0, 0, 10], "edge_v": [10, 0, 0], "material": "m"}],
  "lights": [{"type": "quad", "corner": [-0.5, 4, -0.5], "edge_u": [1, 0, 0], "edge_v": [0, 0, 1], "radiance": 5},
             {"type": "point", "position": [0, 2, 0], "intensity": 1}]
})";

TEST(StatsJson, FiguresDescribeTheRender) {
  ScratchDir dir;
  const std::string scene = dir.write("s.json", kScene).string();
  const std::string stats = (dir / "stats.json").string();
  const RunResult r = run_radiant({"render", scene, "-o", (dir / "o.exr").string(), "--spp", "5", "--estimator",
                                   "light", "--threads", "2", "--stats-json", stats, "--quiet"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"o.exr", "s.json", "stats.json"}));
  std::ifstream in(stats);
  const nlohmann::json j = nlohmann::json::parse(in);
  const uint64_t samples = 8 * 6 * 5;
  EXPECT_EQ(j["width"], 8);
  EXPECT_EQ(j["height"], 6);
  EXPECT_EQ(j["spp"], 5);
  EXPECT_EQ(j["threads"], 2);
  EXPECT_EQ(j["triangles"], 4);  // two quads of two triangles
  EXPECT_EQ(j["camera_samples"], samples);
  EXPECT_EQ(j["rays"]["camera"], samples);
  EXPECT_EQ(j["rays"]["shadow"], 2 * samples);
  EXPECT_EQ(j["rays"]["bsdf"], 0);
  EXPECT_EQ(j["rays"]["total"], 3 * samples);
  const double seconds = j["render_seconds"];
  ASSERT_GT(seconds, 0.0);
  EXPECT_NEAR(double(j["samples_per_second"]), samples / seconds, 1e-6 * samples / seconds);
  EXPECT_NEAR(double(j["rays_per_second"]), 3 * samples / seconds, 1e-6 * 3 * samples / seconds);
  EXPECT_GE(double(j["load_seconds"]), 0.0);
  EXPECT_GE(double(j["bvh_build_seconds"]), 0.0);
  EXPECT_GT(uint64_t(j["peak_rss_bytes"]), uint64_t(1) << 20);
  // The EXR header carries the ray count too.
  const Image image = read_image((dir / "o.exr").string());
  EXPECT_EQ(image.metadata.at("rays_traced"), std::to_string(3 * samples));
}

TEST(StatsJson, UnwritablePathIsAnInputError) {
  ScratchDir dir;
  const std::string scene = dir.write("s.json", kScene).string();
  const RunResult r = run_radiant({"render", scene, "-o", (dir / "o.exr").string(), "--stats-json",
                                   (dir / "missing" / "stats.json").string(), "--quiet"});
  EXPECT_EQ(r.status, 2);
  ASSERT_EQ(r.err_lines().size(), 1u) << r.err;
  EXPECT_NE(r.err.find("--stats-json"), std::string::npos) << r.err;
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"s.json"}));
}

}  // namespace
}  // namespace radiant::test
