// Long renders through the real binary (docs/long_renders.md): 32 + 32
// resumed spp give the pixels of 64 in one go; SIGINT and SIGTERM write a
// checkpoint and exit 128 + signal; a render killed with SIGKILL leaves its
// last periodic checkpoint, a valid EXR that resumes to the same pixels;
// --time-limit stops with the state kept; resume mistakes are bad input;
// adaptive control-variate samples resume exactly, and checkpoints from
// before them resume with a fixed n.
#include "app/binary_runner.h"

#include <radiant/checkpoint.h>
#include <radiant/image_io.h>

#include <gtest/gtest.h>

#include <signal.h>

#include <chrono>
#include <fstream>
#include <thread>

namespace radiant::test {
namespace {

const std::string kScene = source_path("scenes/default.json").string();

// Every float channel of two images, bit for bit.
void expect_same_pixels(const std::string& a, const std::string& b) {
  const Image x = read_image(a), y = read_image(b);
  ASSERT_EQ(x.channels, y.channels);
  ASSERT_EQ(x.width, y.width);
  for (size_t c = 0; c < x.channels.size(); ++c)
    for (size_t i = 0; i < x.planes[c].size(); ++i)
      ASSERT_EQ(x.planes[c][i], y.planes[c][i]) << x.channels[c] << " pixel " << i << " of " << a << " and " << b;
}

// Waits (up to a minute) until `path` exists.
bool wait_for_file(const std::filesystem::path& path, const RadiantProcess& p) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < until) {
    if (std::filesystem::exists(path)) return true;
    if (!p.running()) return std::filesystem::exists(path);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

std::vector<std::string> small(const std::string& out, int spp) {
  return {"render", kScene, "-o", out, "--resolution", "32", "32", "--spp", std::to_string(spp), "--quiet"};
}

TEST(Checkpoint, ThirtyTwoPlusThirtyTwoResumedGiveSixtyFour) {
  ScratchDir dir;
  const std::string once = (dir / "once.exr").string(), half = (dir / "half.exr").string(),
                    resumed = (dir / "resumed.exr").string();
  auto args = small(once, 64);
  args.insert(args.end(), {"--aov", "stderr,albedo,normal,depth"});
  ASSERT_EQ(run_radiant(args).status, 0);
  args = small(half, 32);
  args.insert(args.end(), {"--aov", "stderr,albedo,normal,depth", "--keep-state"});
  ASSERT_EQ(run_radiant(args).status, 0);
  EXPECT_EQ(read_image(half).metadata.at("state"), "resumable");
  const RunResult r = run_radiant({"render", "--resume", half, "--spp", "64", "-o", resumed, "--quiet"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("64 spp"), std::string::npos) << r.out;
  expect_same_pixels(once, resumed);
  // The first run asked to keep the state: the resumed one keeps it too.
  EXPECT_GE(read_image(resumed).uint_channel("state.n"), 0);
}

// --cv-samples adaptive keeps its masks in the checkpoint: 32 + 32 resumed
// give the pixels of 64. A checkpoint from before the flag (no cv_samples
// header) was rendered with a fixed n and resumes as fixed, exactly.
TEST(Checkpoint, AdaptiveControlVariateSamplesResumeAndOldCheckpointsResumeFixed) {
  ScratchDir dir;
  for (const std::string rule : {"adaptive", "fixed"}) {
    SCOPED_TRACE(rule);
    const std::string once = (dir / (rule + "_once.exr")).string(), half = (dir / (rule + "_half.exr")).string();
    auto args = small(once, 64);
    args.insert(args.end(), {"--estimator", "auto", "--cv-samples", rule});
    ASSERT_EQ(run_radiant(args).status, 0);
    args = small(half, 32);
    args.insert(args.end(), {"--estimator", "auto", "--cv-samples", rule, "--keep-state"});
    ASSERT_EQ(run_radiant(args).status, 0);
    Image state = read_image(half);
    EXPECT_EQ(state.metadata.at("cv_samples"), rule);
    if (rule == "adaptive") {
      EXPECT_GE(state.uint_channel("state.cv_seen.hi"), 0) << "no pixel saw penumbra";
    } else {
      // As a checkpoint from before the flag: no header, no masks.
      EXPECT_LT(state.uint_channel("state.cv_seen.hi"), 0);
      state.metadata.erase("cv_samples");
      write_image(state, half);
    }
    const RunResult r = run_radiant({"render", "--resume", half, "--spp", "64", "--quiet"});
    ASSERT_EQ(r.status, 0) << r.err;
    expect_same_pixels(once, half);
    EXPECT_EQ(read_image(half).metadata.at("cv_samples"), rule);
  }
}

TEST(Checkpoint, SigkillLeavesTheLastCheckpointWhichResumes) {
  ScratchDir dir;
  const std::string out = (dir / "out.exr").string(), once = (dir / "once.exr").string();
  auto args = small(out, 256);
  args.insert(args.end(), {"--checkpoint", "0.05"});
  RadiantProcess p(args);
  ASSERT_TRUE(wait_for_file(out, p)) << "no checkpoint was written";
  p.send(SIGKILL);
  p.wait();
  ASSERT_EQ(p.killed_by(), SIGKILL) << "the render finished before it could be killed";
  // The file in place is a whole EXR with its state (a temporary file the
  // kill interrupted may lie beside it; it is never the file itself).
  const Checkpoint ck = read_checkpoint(out);
  EXPECT_GT(ck.film.total_samples(), 0u);
  EXPECT_LT(ck.film.total_samples(), 32u * 32u * 256u);
  EXPECT_EQ(ck.settings.options.spp, 256);
  const RunResult r = run_radiant({"render", "--resume", out, "--quiet"});
  ASSERT_EQ(r.status, 0) << r.err;
  ASSERT_EQ(run_radiant(small(once, 256)).status, 0);
  expect_same_pixels(once, out);
  // A finished render keeps no state unless asked.
  EXPECT_LT(read_image(out).uint_channel("state.n"), 0);
}

TEST(Checkpoint, SigintAndSigtermWriteACheckpointAndExit128PlusSignal) {
  for (const int sig : {SIGINT, SIGTERM}) {
    SCOPED_TRACE(sig == SIGINT ? "SIGINT" : "SIGTERM");
    ScratchDir dir;
    const std::string out = (dir / "out.exr").string();
    auto args = small(out, 1 << 20);
    args.insert(args.end(), {"--checkpoint", "0.05"});
    RadiantProcess p(args);
    ASSERT_TRUE(wait_for_file(out, p));
    p.send(sig);
    const RunResult r = p.wait();
    EXPECT_EQ(r.status, 128 + sig) << r.err;
    const auto lines = r.err_lines();
    ASSERT_EQ(lines.size(), 1u) << r.err;
    EXPECT_NE(lines[0].find(sig == SIGINT ? "interrupted by SIGINT" : "interrupted by SIGTERM"), std::string::npos);
    EXPECT_NE(lines[0].find("radiant render --resume " + out), std::string::npos) << lines[0];
    const Checkpoint ck = read_checkpoint(out);
    EXPECT_EQ(read_image(out).metadata.at("render_end"), "interrupted");
    EXPECT_GT(ck.film.total_samples(), 0u);
    EXPECT_EQ(dir.entries(), std::vector<std::string>{"out.exr"});
  }
}

TEST(Checkpoint, TimeLimitStopsEvenlyAndKeepsTheState) {
  ScratchDir dir;
  const std::string out = (dir / "out.exr").string();
  const RunResult r = run_radiant({"render", kScene, "-o", out, "--resolution", "32", "32", "--time-limit", "0.3",
                                   "--quiet"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("stopped by --time-limit"), std::string::npos) << r.out;
  const Image image = read_image(out);
  EXPECT_EQ(image.metadata.at("render_end"), "time_limit");
  EXPECT_EQ(image.metadata.at("spp"), std::to_string(1 << 24)) << "no --spp: as many samples as the time allows";
  const Checkpoint ck = read_checkpoint(out);
  EXPECT_GE(ck.film.min_samples(), 1u);
  EXPECT_LE(ck.film.max_samples(), std::max(2 * ck.film.min_samples(), ck.film.min_samples() * 5 / 4 + 64));
}

// Bad input around --resume: exit 2, one line naming the file and the
// field, and the checkpoint left as it was.
void expect_resume_error(const std::vector<std::string>& args, const std::string& must_name,
                         const std::string& checkpoint) {
  std::ifstream before_in(checkpoint, std::ios::binary);
  const std::string before((std::istreambuf_iterator<char>(before_in)), {});
  const RunResult r = run_radiant(args);
  EXPECT_EQ(r.status, 2) << r.err;
  const auto lines = r.err_lines();
  ASSERT_EQ(lines.size(), 1u) << r.err;
  EXPECT_NE(lines[0].find(must_name), std::string::npos) << lines[0] << "\nlacks: " << must_name;
  std::ifstream after_in(checkpoint, std::ios::binary);
  const std::string after((std::istreambuf_iterator<char>(after_in)), {});
  EXPECT_TRUE(before == after) << "the checkpoint changed";
}

TEST(Checkpoint, ResumeMistakesAreBadInput) {
  ScratchDir dir;
  // A scene of its own, to change under the checkpoint.
  std::ifstream scene_in(kScene);
  std::string scene_text((std::istreambuf_iterator<char>(scene_in)), {});
  const std::string scene = (dir / "scene.json").string();
  std::filesystem::create_directory(dir / "meshes");
  std::filesystem::copy(source_path("scenes/meshes"), dir / "meshes", std::filesystem::copy_options::recursive);
  std::ofstream(scene) << scene_text;
  const std::string ck = (dir / "ck.exr").string(), plain = (dir / "plain.exr").string();
  ASSERT_EQ(run_radiant({"render", scene, "-o", ck, "--resolution", "8", "8", "--spp", "2", "--keep-state", "--quiet"})
                .status,
            0);
  ASSERT_EQ(run_radiant({"render", scene, "-o", plain, "--resolution", "8", "8", "--spp", "2", "--quiet"}).status, 0);

  expect_resume_error({"render", scene, "--resume", ck}, "--resume: the scene comes from the checkpoint", ck);
  expect_resume_error({"render", "--resume", ck, "--estimator", "light"}, "--estimator: cannot change when resuming", ck);
  expect_resume_error({"render", "--resume", ck, "--resolution", "4", "4"}, "--resolution: cannot change", ck);
  expect_resume_error({"render", "--resume", ck, "--replicates", "4"}, "--replicates: cannot change", ck);
  expect_resume_error({"render", "--resume", plain}, plain + ": header radiant:state: missing", plain);
  expect_resume_error({"render", "--resume", (dir / "none.exr").string()}, "none.exr: file not found", ck);
  expect_resume_error({"render", "--resume", ck, "--time-limit", "0"}, "--time-limit: must be a positive", ck);
  expect_resume_error({"render", "--resume", ck, "--target-error", "1.5"}, "--target-error: expected", ck);
  expect_resume_error({"render", "--resume", ck, "--checkpoint", "-1"}, "--checkpoint", ck);
  std::ofstream(scene, std::ios::app) << "\n";
  expect_resume_error({"render", "--resume", ck}, ck + ": header radiant:scene_digest: the scene file " + scene +
                                                      " has changed", ck);
}

}  // namespace
}  // namespace radiant::test
