// What `radiant render` writes (SPEC.md "Command line"): the default output
// path, the EXR header and AOV channels read back, the PNG preview, flags
// overriding the render block, and nothing at all when writing fails.
#include "app/binary_runner.h"

#include <radiant/image_io.h>

#include <gtest/gtest.h>

#include <pty.h>
#include <sys/wait.h>
#include <unistd.h>

#include <string>
#include <vector>

namespace radiant::test {
namespace {

// A white Lambert sphere of radius 0.5 at the origin seen from z = 3: the
// centre pixel sees the sphere's front at depth 2.5 with normal +z.
constexpr const char* kScene = R"({
  "camera": {"position": [0, 0, 3], "look_at": [0, 0, 0], "fov_y": 30, "resolution": [9, 7]},
  "materials": {"white": {"type": "lambert", "albedo": [0.8, 0.6, 0.4]}},
  "shapes": [{"type": "sphere", "center": [0, 0, 0], "radius": 0.5, "material": "white"}],
  "lights": [{"type": "point", "position": [0, 1, 3], "intensity": 2}],
  "render": {"spp": 2, "estimator": "mis", "sampler": "sobol", "seed": 3}
})";

TEST(Output, DefaultOutputIsTheSceneWithExr) {
  ScratchDir dir;
  dir.write("room.json", kScene);
  const RunResult r = run_radiant({"render", "room.json"}, dir.path());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"room.exr", "room.json"}));
  EXPECT_NE(r.out.find("room.exr"), std::string::npos) << r.out;
  // Not a terminal: no progress bar, nothing on stderr.
  EXPECT_TRUE(r.err.empty()) << r.err;
}

TEST(Output, ExrHeaderAovChannelsAndPngPreview) {
  ScratchDir dir;
  const std::string scene = dir.write("s.json", kScene).string();
  const std::string exr = (dir / "out.exr").string(), png = (dir / "preview.png").string();
  const RunResult r = run_radiant({"render", scene, "-o", exr, "--preview", png, "--aov", "albedo,normal,depth,stderr",
                                   "--spp", "5", "--estimator", "light", "--sampler", "stratified", "--seed", "11",
                                   "--shading", "reference", "--no-shadows", "--quiet"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find(exr), std::string::npos);
  EXPECT_NE(r.out.find(png), std::string::npos);
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"out.exr", "preview.png", "s.json"}));

  const Image image = read_image(exr);
  EXPECT_EQ(image.width, 9);
  EXPECT_EQ(image.height, 7);
  const std::vector<std::string> channels = {"R",        "G",        "B",        "albedo.R", "albedo.G",
                                             "albedo.B", "normal.X", "normal.Y", "normal.Z", "depth.Z",
                                             "stderr.R", "stderr.G", "stderr.B"};
  std::vector<std::string> got = image.channels;
  std::sort(got.begin(), got.end());
  std::vector<std::string> want = channels;
  std::sort(want.begin(), want.end());
  EXPECT_EQ(got, want);

  // The header: flags override the scene's render block (spp 2, seed 3).
  const auto meta = [&image](const std::string& key) {
    const auto it = image.metadata.find(key);
    return it == image.metadata.end() ? std::string("<missing>") : it->second;
  };
  EXPECT_EQ(meta("spp"), "5");
  EXPECT_EQ(meta("estimator"), "light");
  EXPECT_EQ(meta("sampler"), "stratified");
  EXPECT_EQ(meta("seed"), "11");
  EXPECT_EQ(meta("shading"), "reference");
  EXPECT_EQ(meta("shadows"), "off");
  EXPECT_EQ(meta("version"), RADIANT_VERSION);
  const double seconds = std::stod(meta("render_time_seconds"));
  EXPECT_GE(seconds, 0.0);
  EXPECT_LT(seconds, 60.0);

  // The AOVs at the centre pixel: the sphere's front.
  const int cx = 4, cy = 3;
  EXPECT_NEAR(image.at(image.channel("albedo.R"), cx, cy), 0.8f, 1e-6f);
  EXPECT_NEAR(image.at(image.channel("albedo.G"), cx, cy), 0.6f, 1e-6f);
  EXPECT_NEAR(image.at(image.channel("albedo.B"), cx, cy), 0.4f, 1e-6f);
  EXPECT_NEAR(image.at(image.channel("normal.Z"), cx, cy), 1.0f, 0.03f);  // a pixel spans ~10 degrees of the sphere
  EXPECT_NEAR(image.at(image.channel("depth.Z"), cx, cy), 2.5f, 0.01f);
  // A corner pixel misses the sphere: no albedo, no depth.
  EXPECT_EQ(image.at(image.channel("depth.Z"), 0, 0), 0.0f);
  EXPECT_EQ(image.at(image.channel("albedo.R"), 0, 0), 0.0f);

  const Image preview = read_image(png);
  EXPECT_EQ(preview.width, 9);
  EXPECT_EQ(preview.height, 7);
  EXPECT_GE(preview.channel("R"), 0);
  // The preview is the sRGB encoding of the render, quantised to 8 bits.
  const float lin = image.at(image.channel("R"), cx, cy);
  EXPECT_NEAR(preview.at(preview.channel("R"), cx, cy), linear_to_srgb(lin), 0.6f / 255.0f);
}

TEST(Output, ScenesRenderBlockIsUsedWithoutFlags) {
  ScratchDir dir;
  const std::string scene = dir.write("s.json", kScene).string();
  const std::string exr = (dir / "out.exr").string();
  ASSERT_EQ(run_radiant({"render", scene, "-o", exr}).status, 0);
  const Image image = read_image(exr);
  EXPECT_EQ(image.metadata.at("spp"), "2");
  EXPECT_EQ(image.metadata.at("seed"), "3");
  EXPECT_EQ(image.metadata.at("shadows"), "on");
  EXPECT_EQ(image.channels, (std::vector<std::string>{"R", "G", "B"}));
}

TEST(Output, AFailedWriteLeavesNeitherFileAndNamesTheReason) {
  // The EXR can be written but the preview cannot: it is a link to /dev/full,
  // a device every write to fails with ENOSPC once the render is done. The
  // finished EXR must not be left behind either, and the message names the
  // file and the OS's reason.
  if (!std::filesystem::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  ScratchDir dir;
  const std::string scene = dir.write("s.json", kScene).string();
  std::filesystem::create_symlink("/dev/full", dir / "p.png");
  const RunResult r = run_radiant({"render", scene, "-o", (dir / "out.exr").string(), "--preview", (dir / "p.png").string()});
  EXPECT_EQ(r.status, 1) << r.err;
  ASSERT_EQ(r.err_lines().size(), 1u) << r.err;
  EXPECT_EQ(r.err_lines()[0], "radiant: render failed: " + (dir / "p.png").string() + ": writing failed: No space left on device");
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"p.png", "s.json"}));
}

// Runs radiant with stdout and stderr on a pseudo-terminal; returns what
// the terminal received.
std::string run_on_terminal(const std::vector<std::string>& args) {
  std::vector<std::string> argv_strings = {RADIANT_BINARY};
  argv_strings.insert(argv_strings.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_strings) argv.push_back(a.data());
  argv.push_back(nullptr);
  int master = -1;
  const pid_t pid = forkpty(&master, nullptr, nullptr, nullptr);
  if (pid == 0) {
    execv(RADIANT_BINARY, argv.data());
    _exit(127);
  }
  if (pid < 0) return "<forkpty failed>";
  std::string out;
  char buf[4096];
  for (;;) {
    const ssize_t n = read(master, buf, sizeof buf);
    if (n <= 0) break;  // EIO once the child has closed the terminal
    out.append(buf, size_t(n));
  }
  close(master);
  int status = 0;
  waitpid(pid, &status, 0);
  return out;
}

TEST(Output, ProgressBarOnlyOnATerminalAndNotWhenQuiet) {
  // The bar appears once a render has run for half a second. Whether this
  // one does depends on the machine, so the render time it reports decides
  // what to expect. (Not a terminal: see DefaultOutputIsTheSceneWithExr.)
  ScratchDir dir;
  // About a second on one thread: many shadow rays to a quad light.
  const std::string slow = dir.write("slow.json", R"({
    "camera": {"position": [0, 1, 3], "look_at": [0, 0.5, 0], "resolution": [64, 64]},
    "materials": {"white": {"type": "lambert", "albedo": 0.7}},
    "shapes": [{"type": "quad", "corner": [-2, 0, -2], "edge_u": [0, 0, 4], "edge_v": [4, 0, 0], "material": "white"},
               {"type": "sphere", "center": [0, 0.5, 0], "radius": 0.5, "material": "white"}],
    "lights": [{"type": "quad", "corner": [-0.5, 2, -0.5], "edge_u": [1, 0, 0], "edge_v": [0, 0, 1], "radiance": 5}]
  })").string();
  const std::string shown = run_on_terminal({"render", slow, "-o", (dir / "a.exr").string(), "--spp", "16",
                                             "--light-samples", "48", "--threads", "1"});
  const auto pos = shown.find(" s, mean relative stderr");
  ASSERT_NE(pos, std::string::npos) << shown;
  const double seconds = std::stod(shown.substr(shown.rfind(", ", pos) + 2));
  const bool bar = shown.find("samples/s") != std::string::npos && shown.find("100.0%") != std::string::npos;
  if (seconds > 0.6) EXPECT_TRUE(bar) << shown;
  if (seconds < 0.45) EXPECT_FALSE(bar) << shown;
  if (bar) EXPECT_NE(shown.find("100.0%  "), std::string::npos);  // ends full, then the summary line

  const std::string scene = dir.write("s.json", kScene).string();
  const std::string q = run_on_terminal({"render", scene, "-o", (dir / "b.exr").string(), "--quiet"});
  EXPECT_EQ(q.find("samples/s"), std::string::npos) << q;
  EXPECT_NE(q.find("wrote "), std::string::npos) << q;
}

}  // namespace
}  // namespace radiant::test
