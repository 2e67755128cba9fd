// The same scene, flags and seed give the same pixels whatever the number of
// threads (SPEC.md), for every sampler: through the library's render() and
// through the binary's EXR files.
#include "app/binary_runner.h"
#include "app/noisy_scene.h"
#include "support/scene_support.h"

#include <radiant/image_io.h>
#include <radiant/render.h>

#include <gtest/gtest.h>

#include <cstring>

namespace radiant::test {
namespace {

// Several tiles (16 px) per axis.
const std::string kScene = noisy_scene(40, 34);

const SamplerType kSamplers[] = {SamplerType::Independent, SamplerType::Stratified, SamplerType::Sobol};

bool same_pixels(const Image& a, const Image& b) {
  if (a.width != b.width || a.height != b.height || a.channels != b.channels) return false;
  for (size_t c = 0; c < a.planes.size(); ++c) {
    if (std::memcmp(a.planes[c].data(), b.planes[c].data(), a.planes[c].size() * sizeof(float)) != 0) return false;
  }
  return true;
}

TEST(Determinism, RenderIsBitIdenticalForOneTwoAndAllThreads) {
  const Scene scene = scene_from_json(kScene);
  for (SamplerType sampler : kSamplers) {
    SCOPED_TRACE(to_string(sampler));
    RenderOptions o;
    o.spp = 4;
    o.sampler = sampler;
    o.seed = 5;
    o.threads = 1;
    const Image one = render(scene, o, {"stderr", "albedo", "normal", "depth"});
    o.threads = 2;
    const Image two = render(scene, o, {"stderr", "albedo", "normal", "depth"});
    o.threads = 0;
    const Image all = render(scene, o, {"stderr", "albedo", "normal", "depth"});
    EXPECT_TRUE(same_pixels(one, two));
    EXPECT_TRUE(same_pixels(one, all));
    // The comparison is sharp enough to see another seed.
    o.seed = 6;
    EXPECT_FALSE(same_pixels(one, render(scene, o, {"stderr", "albedo", "normal", "depth"})));
  }
}

TEST(Determinism, BinaryWritesTheSameExrForAnyThreadCount) {
  ScratchDir dir;
  const std::string scene = dir.write("s.json", kScene).string();
  for (const char* sampler : {"independent", "stratified", "sobol"}) {
    SCOPED_TRACE(sampler);
    const std::string a = (dir / (std::string(sampler) + "-1.exr")).string();
    const std::string b = (dir / (std::string(sampler) + "-all.exr")).string();
    const std::vector<std::string> common = {"render", scene, "--spp", "3", "--sampler", sampler, "--seed", "9",
                                             "--aov", "stderr", "--quiet"};
    std::vector<std::string> args1 = common, args2 = common;
    args1.insert(args1.end(), {"--threads", "1", "-o", a});
    args2.insert(args2.end(), {"--threads", "0", "-o", b});
    ASSERT_EQ(run_radiant(args1).status, 0);
    ASSERT_EQ(run_radiant(args2).status, 0);
    const Image ia = read_image(a), ib = read_image(b);
    EXPECT_TRUE(same_pixels(ia, ib));
    EXPECT_EQ(ia.metadata.at("sampler"), sampler);
  }
}

}  // namespace
}  // namespace radiant::test
