// The classic shading modes through the binary (docs/shading_modes.md): an
// area-lit scene is lit by its lights' stand-ins, with one warning line that
// names them and the EXR header key stand_ins; a scene without any light
// renders black with a warning.
#include "app/binary_runner.h"

#include <radiant/image_io.h>

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace radiant::test {
namespace {

double mean_red(const Image& image) {
  double sum = 0.0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) sum += image.at(0, x, y);
  return sum / (double(image.width) * image.height);
}

TEST(ShadingModes, QuadLitSceneUnderPhongIsLitByItsStandInWithOneWarning) {
  ScratchDir dir;
  const std::string scene = source_path("scenes/bench/quad_occlusion.json").string();
  const std::string out = (dir / "q.exr").string(), ref = (dir / "ref.exr").string();
  const RunResult r =
      run_radiant({"render", scene, "--shading", "phong", "--resolution", "24", "24", "--spp", "1", "-o", out});
  ASSERT_EQ(r.status, 0) << r.err;
  const std::vector<std::string> lines = r.err_lines();
  ASSERT_EQ(lines.size(), 1u) << r.err;
  EXPECT_EQ(lines[0].rfind("warning: ", 0), 0u) << lines[0];
  EXPECT_NE(lines[0].find("quad_occlusion.json: --shading phong: the local models stand in for extended lights "
                          "with quad -> point light at its centre, intensity L A cos(theta)"),
            std::string::npos)
      << lines[0];
  const Image image = read_image(out);
  EXPECT_EQ(image.metadata.at("stand_ins"), "quad -> point light at its centre, intensity L A cos(theta)");

  // Not black: near the reference's brightness (the stand-in's shadows are
  // hard and its falloff that of a point, so only roughly).
  const RunResult rr = run_radiant({"render", scene, "--resolution", "24", "24", "--spp", "16", "-o", ref});
  ASSERT_EQ(rr.status, 0) << rr.err;
  EXPECT_TRUE(rr.err.empty()) << rr.err;  // the reference needs no stand-in
  const Image reference = read_image(ref);
  EXPECT_EQ(reference.metadata.count("stand_ins"), 0u);
  const double classic_mean = mean_red(image), reference_mean = mean_red(reference);
  EXPECT_GT(classic_mean, 0.5 * reference_mean) << classic_mean << " vs " << reference_mean;
  EXPECT_LT(classic_mean, 2.0 * reference_mean) << classic_mean << " vs " << reference_mean;
}

TEST(ShadingModes, SceneWithoutLightWarnsAndRendersBlack) {
  ScratchDir dir;
  const std::string scene = dir.write("dark.json", R"({
    "camera": {"position": [0, 0, 3], "look_at": [0, 0, 0], "resolution": [8, 8]},
    "materials": {"m": {"type": "lambert", "albedo": 0.8}},
    "shapes": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "m"}]
  })").string();
  for (const std::string mode : {"reference", "flat"}) {
    const std::string out = (dir / (mode + ".exr")).string();
    const RunResult r = run_radiant({"render", scene, "--shading", mode, "--spp", "1", "-o", out});
    ASSERT_EQ(r.status, 0) << r.err;
    const std::vector<std::string> lines = r.err_lines();
    ASSERT_EQ(lines.size(), 1u) << r.err;
    EXPECT_EQ(lines[0], "warning: " + scene + ": the scene has no light: the render is black");
    const Image image = read_image(out);
    EXPECT_EQ(mean_red(image), 0.0);
    if (mode == "flat") EXPECT_EQ(image.metadata.at("stand_ins"), "none");
  }
}

}  // namespace
}  // namespace radiant::test
