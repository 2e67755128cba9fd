// radiant-mpi under mpirun (docs/scale_out.md): the pixels of 2 and 3 ranks
// are those of one process, in every channel, state included, with a fixed
// spp, with --target-error and across a time-limited run resumed on another
// rank count; a rank killed mid-render ends the job with its checkpoint
// intact; a rank without the scene ends it with status 2 and nothing
// written. Skipped, with the reason, when radiant-mpi was not built.
#include <gtest/gtest.h>

#include <radiant/image_io.h>

#include <signal.h>

#include <nlohmann/json.hpp>

#include <chrono>
#include <fstream>
#include <sstream>
#include <cstring>
#include <thread>

#include "app/binary_runner.h"
#include "app/mpi_runner.h"

namespace radiant::test {
namespace {

using Args = std::vector<std::string>;

class Mpi : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string why;
    if (!mpi_available(&why)) GTEST_SKIP() << why;
  }
};

Args operator+(Args a, const Args& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// The default scene and an all-lights Monte Carlo scene with every AOV
// (independent sampler: no replicates), small.
Args default_scene() {
  return {source_path("scenes/default.json").string(), "--resolution", "40", "30", "--quiet"};
}
Args all_lights_scene() {
  return {source_path("scenes/envmaps/all_lights.json").string(), "--resolution", "32", "24", "--sampler",
          "independent", "--aov", "albedo,normal,depth,stderr", "--quiet"};
}

std::string read_image_text(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Every float and state channel of the two EXRs, bit for bit.
::testing::AssertionResult same_pixels(const std::string& a, const std::string& b) {
  const Image x = read_image(a), y = read_image(b);
  if (x.channels != y.channels || x.uint_channels != y.uint_channels || x.width != y.width || x.height != y.height)
    return ::testing::AssertionFailure() << a << " and " << b << " differ in size or channels";
  for (size_t c = 0; c < x.planes.size(); ++c)
    if (std::memcmp(x.planes[c].data(), y.planes[c].data(), x.planes[c].size() * sizeof(float)) != 0)
      return ::testing::AssertionFailure() << "channel " << x.channels[c] << " differs";
  for (size_t c = 0; c < x.uint_planes.size(); ++c)
    if (x.uint_planes[c] != y.uint_planes[c])
      return ::testing::AssertionFailure() << "state channel " << x.uint_channels[c] << " differs";
  if (x.uint_planes.empty()) return ::testing::AssertionFailure() << a << " has no state channels";
  return ::testing::AssertionSuccess();
}

uint64_t camera_samples(const std::filesystem::path& stats) {
  return nlohmann::json::parse(read_image_text(stats)).at("camera_samples").get<uint64_t>();
}

// radiant-mpi on 2 and 3 ranks against radiant on one, same flags: the same
// pixels, and the same samples drawn (no rank redraws a pixel from scratch,
// which would give the same bits at a higher cost).
void expect_ranks_match_one_process(const Args& render) {
  ScratchDir d;
  const std::string one = (d / "one.exr").string();
  ASSERT_EQ(run_radiant(Args{"render"} + render +
                        Args{"-o", one, "--keep-state", "--threads", "2", "--stats-json", (d / "one.json").string()})
                .status,
            0);
  for (int ranks : {2, 3}) {
    const std::string out = (d / ("ranks" + std::to_string(ranks) + ".exr")).string();
    const RunResult r = run_mpirun(
        mpirun_args(ranks, Args{"render"} + render +
                               Args{"-o", out, "--keep-state", "--threads", ranks == 2 ? "2" : "1", "--stats-json",
                                    (d / "ranks.json").string()}));
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_TRUE(same_pixels(one, out)) << ranks << " ranks";
    EXPECT_EQ(camera_samples(d / "ranks.json"), camera_samples(d / "one.json")) << ranks << " ranks";
  }
}

TEST_F(Mpi, FixedSppOnTwoAndThreeRanksIsBitIdenticalToOneProcess) {
  expect_ranks_match_one_process(default_scene() + Args{"--spp", "12"});
  expect_ranks_match_one_process(all_lights_scene() + Args{"--spp", "6"});
}

TEST_F(Mpi, TargetErrorOnTwoAndThreeRanksIsBitIdenticalToOneProcess) {
  expect_ranks_match_one_process(default_scene() + Args{"--target-error", "0.08", "--min-spp", "4", "--spp", "256"});
}

TEST_F(Mpi, ATimeLimitedRunResumedOnAnotherRankCountHasTheUninterruptedPixels) {
  ScratchDir d;
  const Args render = default_scene() + Args{"--spp", "512"};
  const std::string one = (d / "one.exr").string(), ck = (d / "ck.exr").string(), ck1 = (d / "ck1.exr").string();
  ASSERT_EQ(run_radiant(Args{"render"} + render + Args{"-o", one, "--keep-state"}).status, 0);
  const RunResult stopped = run_mpirun(mpirun_args(3, Args{"render"} + render + Args{"-o", ck, "--time-limit", "0.05",
                                                                                     "--threads", "1"}));
  ASSERT_EQ(stopped.status, 0) << stopped.err;
  ASSERT_EQ(read_image(ck).metadata.at("render_end"), "time_limit");
  std::filesystem::copy_file(ck, ck1);
  // On 2 ranks, and on one machine without MPI.
  const RunResult resumed = run_mpirun(mpirun_args(2, {"render", "--resume", ck, "--keep-state", "--quiet"}));
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_TRUE(same_pixels(one, ck));
  ASSERT_EQ(run_radiant({"render", "--resume", ck1, "--keep-state", "--quiet"}).status, 0);
  EXPECT_TRUE(same_pixels(one, ck1));
}

TEST_F(Mpi, AKilledRankEndsTheJobNamingItAndTheLastCheckpointResumes) {
  ScratchDir d;
  const Args render = {source_path("scenes/default.json").string(), "--resolution", "32", "24", "--spp", "2048",
                       "--quiet"};
  const std::string one = (d / "one.exr").string(), ck = (d / "ck.exr").string();
  MpiJob job(mpirun_args(2, Args{"render"} + render + Args{"-o", ck, "--checkpoint", "0.2", "--threads", "1"}));
  // Once the first checkpoint is there, rank 1 dies.
  const auto start = std::chrono::steady_clock::now();
  while (!std::filesystem::exists(ck) && std::chrono::steady_clock::now() - start < std::chrono::seconds(60))
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_TRUE(std::filesystem::exists(ck)) << "no checkpoint within 60 s";
  const int pid = job.rank_pid(1, ck);
  ASSERT_GT(pid, 0);
  ASSERT_EQ(::kill(pid, SIGKILL), 0);
  RunResult ended;
  ASSERT_TRUE(job.wait(30.0, ended)) << "the job did not end within 30 s of the kill";
  EXPECT_NE(ended.status, 0);
  EXPECT_NE(ended.err.find("rank 1"), std::string::npos) << ended.err;
  // The checkpoint continues, on one process, to the uninterrupted pixels.
  // The periodic checkpoint, or the one rank 0 wrote when mpirun signalled it.
  const std::string end = read_image(ck).metadata.at("render_end");
  EXPECT_TRUE(end == "checkpoint" || end == "interrupted") << end;
  const RunResult resumed = run_radiant({"render", "--resume", ck, "--keep-state", "--quiet"});
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  ASSERT_EQ(run_radiant(Args{"render"} + render + Args{"-o", one, "--keep-state"}).status, 0);
  EXPECT_TRUE(same_pixels(one, ck));
}

// Rank 1 runs in a directory without the scene (another machine).
TEST_F(Mpi, ARankWithoutTheSceneEndsTheJobWithStatus2AndNothingWritten) {
  ScratchDir here, there;
  here.write("s.json",
             R"({"camera": {"position": [0, 0, 3], "look_at": [0, 0, 0], "fov_y": 40, "resolution": [8, 8]},
                 "materials": {"grey": {"type": "lambert", "albedo": 0.5}},
                 "shapes": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "grey"}],
                 "lights": [{"type": "point", "position": [2, 2, 2], "intensity": 5}]})");
  const Args render = {"render", "s.json", "-o", "out.exr", "--preview", "out.png", "--quiet"};
  Args args = mpirun_args(1, {});
  args.pop_back();  // the binary comes after -wdir
  const std::string binary = mpirun_args(1, {}).back();
  args = args + Args{"-wdir", here.path().string(), binary} + render +
         Args{":", "-np", "1", "-wdir", there.path().string(), binary} + render;
  const RunResult r = run_mpirun(args);
  EXPECT_EQ(r.status, 2);
  int ours = 0;
  for (const std::string& line : r.err_lines())
    if (line.rfind("radiant:", 0) == 0) {
      ++ours;
      EXPECT_NE(line.find("rank 1"), std::string::npos) << line;
      EXPECT_NE(line.find("s.json"), std::string::npos) << line;
    }
  EXPECT_EQ(ours, 1) << r.err;
  EXPECT_EQ(here.entries(), std::vector<std::string>{"s.json"});
  EXPECT_TRUE(there.entries().empty());
}

TEST_F(Mpi, BadInputOnRankZeroIsOneLineAndStatus2) {
  ScratchDir d;
  const RunResult r = run_mpirun(mpirun_args(2, {"render", (d / "missing.json").string(), "--quiet"}));
  EXPECT_EQ(r.status, 2);
  int ours = 0;
  for (const std::string& line : r.err_lines()) ours += line.rfind("radiant:", 0) == 0;
  EXPECT_EQ(ours, 1) << r.err;
  EXPECT_TRUE(d.entries().empty());
}

}  // namespace
}  // namespace radiant::test
