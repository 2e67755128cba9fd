// EXR and PNG through OpenImageIO: float channels and header metadata
// survive a round trip bit for bit; the PNG preview is exposure-scaled and
// sRGB-encoded; failed writes leave nothing behind.
#include "app/binary_runner.h"

#include <radiant/error.h>
#include <radiant/image_io.h>

#include <gtest/gtest.h>

namespace radiant::test {
namespace {

Image test_image() {
  Image image(5, 3, {"R", "G", "B", "depth.Z"});
  for (size_t c = 0; c < image.planes.size(); ++c)
    for (size_t i = 0; i < image.planes[c].size(); ++i) image.planes[c][i] = 0.01f * float(i) + 0.37f * float(c) + 1e-7f;
  image.planes[0][0] = 1234.5f;   // HDR values survive
  image.planes[1][0] = 0.0f;
  image.metadata = {{"spp", "64"}, {"estimator", "mis"}, {"render_time_seconds", "1.25"}};
  return image;
}

TEST(ImageIo, ExrRoundTripKeepsChannelsPixelsAndHeader) {
  ScratchDir dir;
  const Image image = test_image();
  const std::string path = (dir / "a.exr").string();
  write_image(image, path);
  const Image back = read_image(path);
  EXPECT_EQ(back.width, 5);
  EXPECT_EQ(back.height, 3);
  for (const std::string& name : image.channels) {
    const int c = back.channel(name);
    ASSERT_GE(c, 0) << name;
    EXPECT_EQ(back.planes[c], image.planes[image.channel(name)]) << name;  // exact floats
  }
  for (const auto& [k, v] : image.metadata) EXPECT_EQ(back.metadata.at(k), v) << k;
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"a.exr"});
}

TEST(ImageIo, SrgbTransferFunction) {
  EXPECT_EQ(linear_to_srgb(0.0f), 0.0f);
  EXPECT_EQ(linear_to_srgb(-1.0f), 0.0f);
  EXPECT_EQ(linear_to_srgb(1.0f), 1.0f);
  EXPECT_EQ(linear_to_srgb(7.0f), 1.0f);
  EXPECT_NEAR(linear_to_srgb(0.0031308f), 0.04045f, 1e-5f);  // where the two pieces meet
  EXPECT_NEAR(linear_to_srgb(0.5f), 0.735357f, 1e-5f);
  EXPECT_NEAR(linear_to_srgb(0.18f), 0.461356f, 1e-5f);
}

TEST(ImageIo, PngIsExposureScaledSrgb) {
  ScratchDir dir;
  Image image(3, 1, {"R", "G", "B"});
  const float values[3] = {0.02f, 0.1f, 0.3f};
  for (int c = 0; c < 3; ++c)
    for (int x = 0; x < 3; ++x) image.at(c, x, 0) = values[x];
  const std::string path = (dir / "p.png").string();
  write_image(image, path, /*exposure=*/1.0f);
  const Image back = read_image(path);
  for (int x = 0; x < 3; ++x) {
    const float expected = std::round(255.0f * linear_to_srgb(2.0f * values[x])) / 255.0f;
    EXPECT_NEAR(back.at(back.channel("G"), x, 0), expected, 1e-6f) << x;
    // Neither the unexposed nor the linear value would pass.
    EXPECT_GT(std::abs(linear_to_srgb(values[x]) - expected), 2.0f / 255.0f);
    EXPECT_GT(std::abs(2.0f * values[x] - expected), 2.0f / 255.0f);
  }
}

TEST(ImageIo, AFailedWriteOfSeveralFilesLeavesNone) {
  ScratchDir dir;
  const Image image = test_image();
  EXPECT_THROW(write_images(image, {(dir / "a.exr").string(), "/proc/radiant-test/b.png"}), RenderError);
  EXPECT_TRUE(dir.entries().empty());
  write_images(image, {(dir / "a.exr").string(), (dir / "b.png").string()});
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"a.exr", "b.png"}));
}

TEST(ImageIo, OutputPathsAreCheckedBeforeRendering) {
  ScratchDir dir;
  EXPECT_NO_THROW(check_output_path((dir / "x.exr").string(), "-o"));
  EXPECT_NO_THROW(check_output_path((dir / "x.png").string(), "--preview"));
  EXPECT_THROW(check_output_path((dir / "x.nope").string(), "-o"), InputError);
  EXPECT_THROW(check_output_path((dir / "x").string(), "-o"), InputError);
  EXPECT_THROW(check_output_path((dir / "missing" / "x.exr").string(), "-o"), InputError);
  EXPECT_THROW(check_output_path(dir.path().string() + "/", "-o"), InputError);
  EXPECT_TRUE(dir.entries().empty());
}

TEST(ImageIo, ReadingAMissingImageIsAnInputError) {
  ScratchDir dir;
  EXPECT_THROW(read_image((dir / "none.exr").string()), InputError);
  const auto junk = dir.write("junk.exr", "not an image");
  EXPECT_THROW(read_image(junk.string()), InputError);
}

}  // namespace
}  // namespace radiant::test
