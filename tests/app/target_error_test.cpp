// --target-error through the binary (issue 15 item 7): a pixel with fewer
// than 2 samples has an unknown error, never 0, so --min-spp 1 cannot stop a
// render at 1 spp; an unknown stderr is written as -1 and the header's mean
// relative stderr as inf.
#include "app/binary_runner.h"

#include <radiant/image_io.h>

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace radiant::test {
namespace {

const std::string kScene = source_path("scenes/default.json").string();

TEST(TargetError, MinSppOneNeverClaimsAOneSampleImageConverged) {
  for (const char* sampler : {"sobol", "independent", "stratified"}) {
    ScratchDir dir;
    const std::string out = (dir / "te.exr").string();
    const RunResult r = run_radiant({"render", kScene, "--resolution", "64", "64", "--target-error", "0.05",
                                     "--min-spp", "1", "--sampler", sampler, "--spp", "4096", "--aov", "stderr",
                                     "-o", out, "--quiet"});
    ASSERT_EQ(r.status, 0) << r.err;
    const Image im = read_image(out);
    EXPECT_GE(std::stoi(im.metadata.at("samples_min")), 2) << sampler;
    const double e = std::stod(im.metadata.at("mean_relative_stderr"));
    EXPECT_GT(e, 0.0) << sampler;
    EXPECT_LE(e, 0.05) << sampler;
    const int c = im.channel("stderr.G");
    ASSERT_GE(c, 0);
    size_t positive = 0;
    for (float v : im.planes[c]) {
      EXPECT_GE(v, 0.0f) << sampler << ": an unknown error left in a finished render";
      positive += v > 0.0f;
    }
    EXPECT_GT(positive, im.planes[c].size() / 2) << sampler;
  }
}

TEST(TargetError, OneSampleHasAnUnknownErrorNotZero) {
  ScratchDir dir;
  const std::string out = (dir / "one.exr").string();
  const RunResult r = run_radiant({"render", kScene, "--resolution", "16", "16", "--spp", "1", "--aov", "stderr",
                                   "-o", out, "--quiet"});
  ASSERT_EQ(r.status, 0) << r.err;
  const Image im = read_image(out);
  EXPECT_TRUE(std::isinf(std::stod(im.metadata.at("mean_relative_stderr"))));
  const int c = im.channel("stderr.R");
  ASSERT_GE(c, 0);
  for (int k = 0; k < 3; ++k)
    for (float v : im.planes[c + k]) EXPECT_EQ(v, -1.0f);
}

}  // namespace
}  // namespace radiant::test
