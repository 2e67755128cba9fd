// Image formats after the split of image I/O (docs/image_formats.md): EXR
// through OpenEXR itself, the rest through the OpenImageIO module
// radiant_oiio, loaded only when needed. The EXRs are the ones OpenImageIO
// wrote and read (checked against OpenImageIO itself, which this test binary
// links), the radiant executable does not link OpenImageIO, the other
// formats still work through it, and a missing module is bad input.
#include "app/bad_input.h"
#include "app/binary_runner.h"

#include <radiant/error.h>
#include <radiant/image_io.h>

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>

namespace radiant::test {
namespace {

// What `ldd` says about a file: every shared library the loader maps for it.
std::string ldd(const std::string& file) {
  std::string text;
  FILE* pipe = ::popen(("ldd '" + file + "' 2>&1").c_str(), "r");
  if (!pipe) return text;
  char buffer[4096];
  size_t n = 0;
  while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) text.append(buffer, n);
  ::pclose(pipe);
  return text;
}

TEST(ImageFormats, TheExecutableDoesNotLoadOpenImageIO) {
  const std::string libs = ldd(RADIANT_BINARY);
  ASSERT_NE(libs.find("libc.so"), std::string::npos) << libs;  // ldd did run
  EXPECT_NE(libs.find("libOpenEXR"), std::string::npos) << libs;
  EXPECT_EQ(libs.find("OpenImageIO"), std::string::npos) << libs;
  EXPECT_EQ(libs.find("libopencv"), std::string::npos) << libs;
}

// Float channels with HDR, tiny and negative values, exact unsigned ones
// (a checkpoint's state) and names in no particular order.
Image mixed_image() {
  Image image(7, 5, {"R", "G", "B", "albedo.R", "albedo.G", "albedo.B", "depth.Z", "A", "Y", "zeta", "alpha"});
  for (size_t c = 0; c < image.planes.size(); ++c)
    for (size_t i = 0; i < image.planes[c].size(); ++i)
      image.planes[c][i] = (float(i) - 11.0f) * 0.37f * float(c + 1) + 1e-7f * float(c);
  image.planes[0][0] = 65504.0f * 1024.0f;  // beyond half's range
  image.planes[1][3] = 1e-30f;
  image.uint_channels = {"state.n", "state.mean.R.hi", "state.mean.R.lo", "state.target"};
  for (size_t c = 0; c < image.uint_channels.size(); ++c) {
    image.uint_planes.emplace_back(35);
    for (size_t i = 0; i < 35; ++i) image.uint_planes[c][i] = uint32_t(0xFFFFFFFFu - 977u * i * (c + 1));
  }
  image.metadata = {{"spp", "64"}, {"scene", "/a/b c.json"}, {"empty", ""}, {"long", std::string(300, 'x')}};
  return image;
}

TEST(ImageFormats, AnExrReadsBackBitExactAndAsOpenImageIOReadsIt) {
  ScratchDir dir;
  const Image image = mixed_image();
  const std::string path = (dir / "m.exr").string();
  write_image(image, path);
  const Image back = read_image(path);
  ASSERT_EQ(back.width, 7);
  ASSERT_EQ(back.height, 5);
  for (size_t c = 0; c < image.channels.size(); ++c) {
    const int b = back.channel(image.channels[c]);
    ASSERT_GE(b, 0) << image.channels[c];
    EXPECT_EQ(back.planes[b], image.planes[c]) << image.channels[c];
  }
  ASSERT_EQ(back.uint_channels.size(), image.uint_channels.size());
  for (size_t c = 0; c < image.uint_channels.size(); ++c) {
    const int b = back.uint_channel(image.uint_channels[c]);
    ASSERT_GE(b, 0) << image.uint_channels[c];
    EXPECT_EQ(back.uint_planes[b], image.uint_planes[c]) << image.uint_channels[c];
  }
  // An empty string is written, but reads as absent (as OpenImageIO reads it).
  std::map<std::string, std::string> expected = image.metadata;
  expected.erase("empty");
  EXPECT_EQ(back.metadata, expected);

  // OpenImageIO reads the same file: the same channels in the same order,
  // FLOAT and UINT32 as written, the same values, ZIP compression and
  // the radiant:* strings.
  auto in = OIIO::ImageInput::open(path);
  ASSERT_TRUE(in) << OIIO::geterror();
  const OIIO::ImageSpec& spec = in->spec();
  std::vector<std::string> floats, uints;
  ASSERT_EQ(spec.channelformats.size(), size_t(spec.nchannels));
  for (int c = 0; c < spec.nchannels; ++c) {
    const bool is_uint = spec.channelformats[c] == OIIO::TypeDesc::UINT32;
    EXPECT_TRUE(is_uint || spec.channelformats[c] == OIIO::TypeDesc::FLOAT) << spec.channelnames[c];
    (is_uint ? uints : floats).push_back(spec.channelnames[c]);
  }
  EXPECT_EQ(floats, back.channels);
  EXPECT_EQ(uints, back.uint_channels);
  EXPECT_EQ(spec.get_string_attribute("compression"), "zip");
  EXPECT_FALSE(spec.get_string_attribute("DateTime").empty());
  for (const auto& [k, v] : expected) EXPECT_EQ(spec.get_string_attribute("radiant:" + k, "?"), v) << k;
  EXPECT_EQ(spec.get_string_attribute("radiant:empty", "?"), "?");
  std::vector<float> pixels(size_t(spec.width) * spec.height * spec.nchannels);
  ASSERT_TRUE(in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, pixels.data()));
  for (int c = 0, f = 0; c < spec.nchannels; ++c) {
    if (spec.channelformats[c] != OIIO::TypeDesc::FLOAT) continue;
    for (size_t i = 0; i < 35; ++i) ASSERT_EQ(pixels[i * spec.nchannels + c], back.planes[f][i]) << spec.channelnames[c];
    ++f;
  }
}

// An EXR as OpenImageIO wrote them before (radiant's old writer): read_image
// gives what OpenImageIO gives, half channels included.
TEST(ImageFormats, AnExrOpenImageIOWroteReadsAsOpenImageIOReadsIt) {
  ScratchDir dir;
  const std::string path = (dir / "o.exr").string();
  const std::vector<std::string> names = {"Z", "B", "G", "R", "normal.X", "A", "state.n"};
  OIIO::ImageSpec spec(3, 2, int(names.size()), OIIO::TypeDesc::FLOAT);
  spec.channelnames = names;
  spec.channelformats = {OIIO::TypeDesc::HALF,  OIIO::TypeDesc::FLOAT, OIIO::TypeDesc::FLOAT, OIIO::TypeDesc::FLOAT,
                         OIIO::TypeDesc::FLOAT, OIIO::TypeDesc::HALF,  OIIO::TypeDesc::UINT32};
  spec.attribute("radiant:spp", "7");
  spec.attribute("compression", "zip");
  std::vector<float> data(6 * names.size());
  for (size_t i = 0; i < data.size(); ++i) data[i] = 0.25f * float(i) - 3.0f;
  {
    auto out = OIIO::ImageOutput::create(path);
    ASSERT_TRUE(out && out->open(path, spec)) << OIIO::geterror();
    ASSERT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, data.data()));
    out->close();
  }
  const Image back = read_image(path);
  EXPECT_EQ(back.metadata.at("spp"), "7");
  EXPECT_EQ(back.uint_channels, std::vector<std::string>{"state.n"});
  auto in = OIIO::ImageInput::open(path);
  ASSERT_TRUE(in);
  const OIIO::ImageSpec& read = in->spec();
  std::vector<float> pixels(6 * names.size());
  ASSERT_TRUE(in->read_image(0, 0, 0, read.nchannels, OIIO::TypeDesc::FLOAT, pixels.data()));
  std::vector<std::string> order;
  for (int c = 0; c < read.nchannels; ++c) {
    if (read.channelformats[c] == OIIO::TypeDesc::UINT32) continue;
    order.push_back(read.channelnames[c]);
    const int b = back.channel(read.channelnames[c]);
    ASSERT_GE(b, 0) << read.channelnames[c];
    for (size_t i = 0; i < 6; ++i) EXPECT_EQ(back.planes[b][i], pixels[i * read.nchannels + c]) << read.channelnames[c];
  }
  EXPECT_EQ(order, back.channels);
}

constexpr const char* kEnvScene = R"({
  "camera": {"position": [0, 0, 3], "look_at": [0, 0, 0], "fov_y": 40, "resolution": [6, 4]},
  "materials": {"white": {"type": "lambert", "albedo": [0.8, 0.8, 0.8]}},
  "shapes": [{"type": "sphere", "center": [0, 0, 0], "radius": 0.5, "material": "white"}],
  "lights": [{"type": "environment", "file": "FILE"}],
  "render": {"spp": 2}
})";

// A scene lit by the map `map` of `dir`, written next to it as <map>.json.
std::string env_scene(const ScratchDir& dir, const std::string& map) {
  std::string text = kEnvScene;
  text.replace(text.find("FILE"), 4, (dir / map).string());
  return dir.write(map + ".json", text).string();
}

// A small sky: brighter at the top.
Image sky() {
  Image image(8, 4, {"R", "G", "B"});
  for (int c = 0; c < 3; ++c)
    for (int y = 0; y < 4; ++y)
      for (int x = 0; x < 8; ++x) image.at(c, x, y) = 0.2f * float(4 - y) + 0.05f * float(c);
  return image;
}

TEST(ImageFormats, PngOutputAndPngAndHdrEnvironmentMapsWorkThroughTheBinary) {
  for (const std::string map : {"sky.png", "sky.hdr"}) {
    ScratchDir dir;
    write_image(sky(), (dir / map).string());
    const std::string scene = env_scene(dir, map);
    const std::string png = (dir / "out.png").string();
    const RunResult r = run_radiant({"render", scene, "-o", png, "--quiet"});
    ASSERT_EQ(r.status, 0) << map << ": " << r.err;
    const Image out = read_image(png);
    EXPECT_EQ(out.width, 6);
    EXPECT_EQ(out.height, 4);
    float sum = 0.0f;
    for (float v : out.planes[out.channel("G")]) sum += v;
    EXPECT_GT(sum, 0.5f) << map;  // the sky lit the picture
  }
}

// Runs with RADIANT_OIIO_MODULE pointing at nothing, then restores it.
class NoModule {
 public:
  explicit NoModule(const ScratchDir& dir) {
    // This process has its module already; only the child runs without.
    check_output_path((dir / "warm.png").string(), "-o");
    ::setenv("RADIANT_OIIO_MODULE", (dir / "missing" / "radiant_oiio.so").c_str(), 1);
  }
  ~NoModule() { ::unsetenv("RADIANT_OIIO_MODULE"); }
  NoModule(const NoModule&) = delete;
  NoModule& operator=(const NoModule&) = delete;
};

TEST(ImageFormats, AMissingModuleIsBadInputForOtherFormatsOnly) {
  ScratchDir maps;
  write_image(sky(), (maps / "sky.hdr").string());
  write_image(sky(), (maps / "sky.exr").string());
  ScratchDir dir;
  const NoModule no_module(dir);
  const std::string why = "this format needs OpenImageIO, and its module cannot be loaded";
  // An output format other than EXR: refused before rendering.
  const std::string exr_scene = env_scene(maps, "sky.exr");
  expect_bad_input({"render", exr_scene, "-o", (dir / "out.png").string()}, {(dir / "out.png").string(), why},
                   /*add_output=*/false);
  EXPECT_TRUE(dir.entries().empty());
  // An HDR environment map: bad input naming the map.
  expect_bad_input({"render", env_scene(maps, "sky.hdr"), "-o", (dir / "lit.exr").string()},
                   {"lights[0].file: " + (maps / "sky.hdr").string() + ": " + why}, /*add_output=*/false);
  EXPECT_TRUE(dir.entries().empty());
  // EXR in and out needs no module.
  const RunResult r = run_radiant({"render", exr_scene, "-o", (dir / "out.exr").string(), "--quiet"});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"out.exr"});
}

}  // namespace
}  // namespace radiant::test
