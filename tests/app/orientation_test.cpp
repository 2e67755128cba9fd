// Image orientation through the binary: a small emitting sphere placed on
// the ray through the centre of the upper-left pixel (by the camera model of
// docs/scene_format.md: image right is forward x up, y up on the image
// plane, fov_y vertical, the aspect from the resolution) lights that pixel
// and no other, in the EXR and in the PNG preview, for both cameras. The
// files are read back with OpenImageIO directly, not through radiant's own
// reader. A non-square image so that a transposition shows too.
#include "app/binary_runner.h"

#include <OpenImageIO/imageio.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace radiant::test {
namespace {

constexpr int kWidth = 6, kHeight = 4;

struct Pixels {
  int width = 0, height = 0, channels = 0;
  std::vector<float> data;  // scanline order from the file's first line
  float at(int x, int y, int c) const { return data[(size_t(y) * width + x) * channels + c]; }
};

Pixels read_with_oiio(const std::string& path) {
  Pixels p;
  auto in = OIIO::ImageInput::open(path);
  if (!in) {
    ADD_FAILURE() << "cannot open " << path;
    return p;
  }
  const OIIO::ImageSpec& spec = in->spec();
  p.width = spec.width;
  p.height = spec.height;
  p.channels = spec.nchannels;
  p.data.resize(size_t(p.width) * p.height * p.channels);
  if (!in->read_image(0, 0, 0, p.channels, OIIO::TypeDesc::FLOAT, p.data.data())) ADD_FAILURE() << in->geterror();
  in->close();
  return p;
}

// Expects pixel (0, 0) (the file's first pixel: top-left) to be lit, at
// least `lit` in channel 0, and every other pixel to be exactly black.
void expect_only_top_left(const Pixels& p, float lit, const std::string& what) {
  ASSERT_EQ(p.width, kWidth) << what;
  ASSERT_EQ(p.height, kHeight) << what;
  EXPECT_GE(p.at(0, 0, 0), lit) << what << ": the upper-left pixel is dark";
  for (int y = 0; y < p.height; ++y)
    for (int x = 0; x < p.width; ++x)
      if (x != 0 || y != 0) EXPECT_EQ(p.at(x, y, 0), 0.0f) << what << ": pixel (" << x << ", " << y << ") is lit";
}

// Renders `camera` (JSON) looking from the origin along -z with +y up, with
// a sphere of radius r and radiance 50 at `centre`, into an EXR and a PNG.
void render_and_check(const std::string& camera, const double centre[3], double radius, const std::string& what) {
  ScratchDir dir;
  char scene[1024];
  std::snprintf(scene, sizeof scene, R"({
    "camera": %s,
    "lights": [{"type": "sphere", "center": [%.9g, %.9g, %.9g], "radius": %.9g, "radiance": 50}],
    "render": {"spp": 16, "sampler": "stratified"}})",
                camera.c_str(), centre[0], centre[1], centre[2], radius);
  const std::string json = dir.write("s.json", scene).string();
  const std::string exr = (dir / "o.exr").string(), png = (dir / "o.png").string();
  const RunResult r = run_radiant({"render", json, "-o", exr, "--preview", png, "--quiet"});
  ASSERT_EQ(r.status, 0) << r.err;
  // The sphere covers about 1/10 of the pixel: radiance 50 leaves a few
  // units in the EXR and saturates the PNG.
  expect_only_top_left(read_with_oiio(exr), 1.0f, what + " EXR");
  expect_only_top_left(read_with_oiio(png), 1.0f, what + " PNG");
}

TEST(Orientation, UpperLeftPointLandsInUpperLeftPixelPerspective) {
  // The centre of pixel (0, 0) is at film (0.5, 0.5): on the image plane at
  // distance 1, x = -(1 - 1/W) aspect tan(fov/2), y = (1 - 1/H) tan(fov/2).
  const double t = std::tan(20.0 * M_PI / 180.0), aspect = double(kWidth) / kHeight;
  const double x = -(1.0 - 1.0 / kWidth) * aspect * t, y = (1.0 - 1.0 / kHeight) * t;
  const double len = std::sqrt(x * x + y * y + 1.0), d = 10.0;
  const double centre[3] = {d * x / len, d * y / len, -d / len};
  // A pixel there spans ~0.15 rad; the sphere 0.06 rad.
  render_and_check(R"({"position": [0, 0, 0], "look_at": [0, 0, -1], "up": [0, 1, 0], "fov_y": 40,
                       "resolution": [6, 4]})",
                   centre, 0.3, "perspective");
}

TEST(Orientation, UpperLeftPointLandsInUpperLeftPixelOrthographic) {
  // Height 2: pixel (0, 0)'s centre is at x = -(1 - 1/W) aspect, y = 1 - 1/H.
  const double aspect = double(kWidth) / kHeight;
  const double centre[3] = {-(1.0 - 1.0 / kWidth) * aspect, 1.0 - 1.0 / kHeight, -5.0};
  // A pixel is 0.5 wide; the sphere 0.3.
  render_and_check(R"({"type": "orthographic", "position": [0, 0, 0], "look_at": [0, 0, -1], "up": [0, 1, 0],
                       "height": 2, "resolution": [6, 4]})",
                   centre, 0.15, "orthographic");
}

}  // namespace
}  // namespace radiant::test
