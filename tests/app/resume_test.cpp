// What a resume keeps and checks (docs/long_renders.md), through the real
// binary: --keep-state and --preview are remembered by the checkpoint; --spp
// below the samples already drawn is bad input; an edit of any file the
// scene reads (OBJ, MTL, image) stops the resume with one line naming it.
#include "app/binary_runner.h"
#include "app/scene_dir.h"

#include <radiant/image_io.h>

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

namespace radiant::test {
namespace {

namespace fs = std::filesystem;

constexpr const char* kScene = R"({
  "camera": {"position": [0, 0, 3], "look_at": [0, 0, 0], "fov_y": 40, "resolution": [8, 6]},
  "shapes": [{"type": "mesh", "file": "tri.obj"}],
  "lights": [{"type": "point", "position": [0, 1, 3], "intensity": 2},
             {"type": "environment", "file": "sky.hdr"}]
})";

// Exit 2, one line naming `must_name`, and the checkpoint left as it was.
void expect_resume_refused(const std::vector<std::string>& args, const std::string& must_name, const fs::path& ck) {
  const std::string before = read_file(ck);
  const RunResult r = run_radiant(args);
  EXPECT_EQ(r.status, 2) << r.err;
  const auto lines = r.err_lines();
  ASSERT_EQ(lines.size(), 1u) << r.err;
  EXPECT_NE(lines[0].find(must_name), std::string::npos) << lines[0] << "\nlacks: " << must_name;
  EXPECT_TRUE(read_file(ck) == before) << "the checkpoint changed";
}

TEST(Resume, KeepStateAndPreviewAreRememberedAndThePreviewRefreshed) {
  SceneDir s(kScene, 0.25f);
  const std::string ck = s / "k.exr", png = s / "k.png";
  ASSERT_EQ(run_radiant({"render", s.scene, "-o", ck, "--preview", png, "--spp", "2", "--keep-state", "--quiet"}).status, 0);
  fs::remove(png);
  for (const int spp : {8, 16}) {
    SCOPED_TRACE(spp);
    // Neither flag given again: the checkpoint remembers both.
    const RunResult r = run_radiant({"render", "--resume", ck, "--spp", std::to_string(spp), "--quiet"});
    ASSERT_EQ(r.status, 0) << r.err;
    const Image image = read_image(ck);
    EXPECT_EQ(image.metadata.at("state"), "resumable");
    EXPECT_EQ(image.metadata.at("spp"), std::to_string(spp));
    EXPECT_GE(image.uint_channel("state.n"), 0) << "the state was stripped";
    // The preview is the sRGB encoding of the resumed image.
    ASSERT_TRUE(fs::exists(png)) << "the preview was not written";
    const Image preview = read_image(png);
    double worst = 0.0;
    for (int y = 0; y < image.height; ++y)
      for (int x = 0; x < image.width; ++x)
        worst = std::max(worst, double(std::abs(preview.at(preview.channel("G"), x, y) -
                                                linear_to_srgb(image.at(image.channel("G"), x, y)))));
    EXPECT_LE(worst, 0.6 / 255.0);
  }
}

TEST(Resume, ABareResumeOfAFinishedKeptRenderKeepsItsState) {
  // The issue's sequence: a finished --keep-state render resumed with no
  // flag at all has nothing to draw; it must leave the state in place, so
  // that a later resume with more samples goes on from it.
  SceneDir s(kScene, 0.25f);
  const std::string ck = s / "k.exr";
  ASSERT_EQ(run_radiant({"render", s.scene, "-o", ck, "--spp", "8", "--keep-state", "--quiet"}).status, 0);
  const RunResult bare = run_radiant({"render", "--resume", ck, "--quiet"});
  ASSERT_EQ(bare.status, 0) << bare.err;
  const Image kept = read_image(ck);
  ASSERT_EQ(kept.metadata.count("state"), 1u) << "the bare resume stripped the state";
  EXPECT_EQ(kept.metadata.at("state"), "resumable");
  EXPECT_EQ(kept.metadata.at("spp"), "8");
  const RunResult more = run_radiant({"render", "--resume", ck, "--spp", "16", "--quiet"});
  ASSERT_EQ(more.status, 0) << more.err;
  const Image resumed = read_image(ck);
  EXPECT_EQ(resumed.metadata.at("spp"), "16");
  ASSERT_EQ(resumed.metadata.count("state"), 1u) << "the resume stripped the state";
  EXPECT_EQ(resumed.metadata.at("state"), "resumable");
}

TEST(Resume, SppBelowTheSamplesAlreadyDrawnIsBadInput) {
  SceneDir s(kScene, 0.25f);
  const std::string ck = s / "k.exr";
  ASSERT_EQ(run_radiant({"render", s.scene, "-o", ck, "--spp", "8", "--keep-state", "--quiet"}).status, 0);
  expect_resume_refused({"render", "--resume", ck, "--spp", "4"},
                        "--spp: 4 is below the 8 samples per pixel the checkpoint has already drawn", ck);
  // The checkpoint is an input unless it is the output itself.
  expect_resume_refused({"render", "--resume", ck, "-o", s / "b.exr", "--preview", ck},
                        "--preview: " + ck + ": is the same file as the checkpoint being resumed", ck);
  // As many as drawn is no error: nothing more to do.
  EXPECT_EQ(run_radiant({"render", "--resume", ck, "--spp", "8", "--quiet"}).status, 0);
}

TEST(Resume, AnEditedObjMtlOrImageStopsTheResumeNamingTheFile) {
  for (const std::string file : {"tri.obj", "tri.mtl", "sky.hdr"}) {
    SCOPED_TRACE(file);
    SceneDir s(kScene, 0.25f);
    const std::string ck = s / "k.exr";
    ASSERT_EQ(run_radiant({"render", s.scene, "-o", ck, "--spp", "2", "--keep-state", "--quiet"}).status, 0);
    const std::string original = read_file(s / file);
    // The OBJ and MTL get a comment, which changes no pixel; the map's last
    // texel its exponent's lowest bit.
    std::ofstream(s / file, std::ios::app) << (file == "sky.hdr" ? "" : "# edited\n");
    if (file == "sky.hdr") std::ofstream(s / file) << original.substr(0, original.size() - 1) << char(original.back() ^ 1);
    expect_resume_refused({"render", "--resume", ck, "--spp", "4"},
                          ck + ": header radiant:scene_files: " + s / file + " (read by the scene) has changed", ck);
    // Put back, the resume goes on.
    std::ofstream(s / file, std::ios::binary) << original;
    const RunResult r = run_radiant({"render", "--resume", ck, "--spp", "4", "--quiet"});
    EXPECT_EQ(r.status, 0) << r.err;
  }
}

TEST(Resume, ACheckpointWithoutTheNewHeaderKeysStillResumes) {
  // As written before radiant recorded scene_files, keep_state and preview.
  SceneDir s(kScene, 0.25f);
  const std::string ck = s / "k.exr";
  ASSERT_EQ(run_radiant({"render", s.scene, "-o", ck, "--spp", "2", "--keep-state", "--quiet"}).status, 0);
  Image old = read_image(ck);
  for (const char* key : {"scene_files", "keep_state", "preview"}) ASSERT_EQ(old.metadata.erase(key), 1u) << key;
  write_image(old, ck);
  const RunResult r = run_radiant({"render", "--resume", ck, "--spp", "4", "--keep-state", "--quiet"});
  ASSERT_EQ(r.status, 0) << r.err;
  // The resume recorded the files as they are now: an edit is noticed from here on.
  std::ofstream(s / "tri.mtl", std::ios::app) << "# edited\n";
  expect_resume_refused({"render", "--resume", ck, "--spp", "6"}, "tri.mtl (read by the scene) has changed", ck);
}

}  // namespace
}  // namespace radiant::test
