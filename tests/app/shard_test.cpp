// Shards and `radiant merge` (docs/shards.md), through the real binary: the
// shards of a render merged are bit-identical to one process, in every
// channel and the state, also after a shard was resumed to more samples;
// every bad set of shards is exit 2, one line, nothing written.
#include "app/binary_runner.h"
#include "app/noisy_scene.h"
#include "app/scene_dir.h"
#include "support/scene_support.h"

#include <radiant/image_io.h>
#include <radiant/render.h>
#include <radiant/sampler.h>
#include <radiant/shard.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>

namespace radiant::test {
namespace {

namespace fs = std::filesystem;

// 4x3 tiles of 16 pixels, the last row and column partial.
const std::string kMcScene = noisy_scene(60, 40);

// The header keys a merge may write differently from one process: time.
const std::set<std::string> kTimeKeys = {"render_time_seconds", "rays_per_second", "render_time_total_seconds"};

// `also`: keys of the runs' history besides time (rays_traced counts each
// shard's last run, as a resumed render's header does).
void expect_identical(const std::string& merged_path, const std::string& one_path, const std::set<std::string>& also = {}) {
  const Image a = read_image(merged_path), b = read_image(one_path);
  ASSERT_EQ(a.width, b.width);
  ASSERT_EQ(a.height, b.height);
  ASSERT_EQ(a.channels, b.channels);
  ASSERT_EQ(a.uint_channels, b.uint_channels);
  for (size_t c = 0; c < a.planes.size(); ++c)
    EXPECT_EQ(std::memcmp(a.planes[c].data(), b.planes[c].data(), a.planes[c].size() * sizeof(float)), 0)
        << "channel " << a.channels[c];
  for (size_t c = 0; c < a.uint_planes.size(); ++c) EXPECT_TRUE(a.uint_planes[c] == b.uint_planes[c]) << a.uint_channels[c];
  std::set<std::string> keys;
  for (const auto& e : a.metadata) keys.insert(e.first);
  for (const auto& e : b.metadata) keys.insert(e.first);
  for (const std::string& k : keys) {
    if (kTimeKeys.count(k) || also.count(k)) continue;
    EXPECT_EQ(a.metadata.count(k) ? a.metadata.at(k) : "(missing)", b.metadata.count(k) ? b.metadata.at(k) : "(missing)")
        << "header key " << k;
  }
}

struct Case {
  std::string name;
  std::vector<std::string> scene_and_flags;
};

// The scenes: the default scene, small, and the Monte Carlo one above.
std::vector<Case> cases(const ScratchDir& dir) {
  const std::string mc = dir.write("mc.json", kMcScene).string();
  return {{"default", {source_path("scenes/default.json").string(), "--resolution", "50", "35", "--spp", "4",
                       "--aov", "stderr,albedo,normal,depth"}},
          {"mc", {mc, "--spp", "6", "--sampler", "sobol", "--replicates", "3", "--aov", "stderr"}}};
}

std::vector<std::string> with(std::vector<std::string> args, const std::vector<std::string>& more) {
  args.insert(args.end(), more.begin(), more.end());
  return args;
}

RunResult render(const std::vector<std::string>& scene_and_flags, const std::vector<std::string>& more) {
  return run_radiant(with(with({"render"}, scene_and_flags), with({"--quiet"}, more)));
}

TEST(Shards, ThreeShardsMergedAreBitIdenticalToOneProcess) {
  ScratchDir dir;
  for (const Case& c : cases(dir)) {
    // Without the state only once: the channels are the same.
    for (const bool keep : c.name == "mc" ? std::vector<bool>{true, false} : std::vector<bool>{true}) {
      SCOPED_TRACE(c.name + (keep ? " --keep-state" : ""));
      const std::vector<std::string> state = keep ? std::vector<std::string>{"--keep-state"} : std::vector<std::string>{};
      const std::string one = (dir / "one.exr").string();
      ASSERT_EQ(render(c.scene_and_flags, with({"-o", one, "--threads", "2"}, state)).status, 0);
      std::vector<std::string> parts;
      for (int k = 0; k < 3; ++k) {
        parts.push_back((dir / ("part-" + std::to_string(k) + ".exr")).string());
        const RunResult r = render(c.scene_and_flags, with({"--shard", std::to_string(k) + "/3", "-o", parts.back(),
                                                            "--threads", std::to_string(1 + k % 2)}, state));
        ASSERT_EQ(r.status, 0) << r.err;
        EXPECT_EQ(read_image(parts.back()).metadata.at("shard"), std::to_string(k) + "/3");
      }
      // In any order.
      const std::string merged = (dir / "merged.exr").string();
      const RunResult m = run_radiant({"merge", parts[2], parts[0], parts[1], "-o", merged, "--quiet"});
      ASSERT_EQ(m.status, 0) << m.err;
      EXPECT_EQ(m.err, "");
      expect_identical(merged, one);
    }
  }
}

TEST(Shards, AShardResumedToMoreSamplesMergesToTheOneProcessRender) {
  ScratchDir dir;
  const Case c = cases(dir)[1];
  const std::string one = (dir / "one.exr").string();
  ASSERT_EQ(render(c.scene_and_flags, {"-o", one, "--spp", "14", "--keep-state"}).status, 0);
  std::vector<std::string> parts;
  for (int k = 0; k < 3; ++k) {
    parts.push_back((dir / ("part-" + std::to_string(k) + ".exr")).string());
    ASSERT_EQ(render(c.scene_and_flags, {"--shard", std::to_string(k) + "/3", "-o", parts.back(), "--keep-state"}).status, 0);
  }
  // Shards of 6 and of 14 samples are not one render.
  ASSERT_EQ(run_radiant({"render", "--resume", parts[1], "--spp", "14", "--quiet"}).status, 0);
  const RunResult mixed = run_radiant({"merge", parts[0], parts[1], parts[2], "-o", dir / "m.exr"});
  EXPECT_EQ(mixed.status, 2);
  EXPECT_NE(mixed.err.find("header radiant:spp"), std::string::npos) << mixed.err;
  for (const int k : {0, 2}) ASSERT_EQ(run_radiant({"render", "--resume", parts[k], "--spp", "14", "--quiet"}).status, 0);
  const std::string merged = (dir / "merged.exr").string();
  const RunResult m = run_radiant({"merge", parts[0], parts[1], parts[2], "-o", merged, "--quiet"});
  ASSERT_EQ(m.status, 0) << m.err;
  expect_identical(merged, one, {"rays_traced"});
}

// Exit 2, one line holding `must_name`, and nothing new in the directory.
void expect_merge_refused(const ScratchDir& dir, const std::vector<std::string>& files, const std::string& must_name) {
  const std::vector<std::string> before = dir.entries();
  const RunResult r = run_radiant(with(with({"merge"}, files), {"-o", (dir / "out.exr").string(), "--preview",
                                                                 (dir / "out.png").string()}));
  EXPECT_EQ(r.status, 2) << r.err;
  ASSERT_EQ(r.err_lines().size(), 1u) << r.err;
  EXPECT_NE(r.err.find(must_name), std::string::npos) << r.err << "lacks: " << must_name;
  EXPECT_EQ(dir.entries(), before) << "merge wrote something";
}

TEST(Shards, EveryBadSetOfShardsIsExitTwoNamingTheFileAndWritesNothing) {
  ScratchDir dir;
  const std::string scene = dir.write("mc.json", kMcScene).string();
  const std::vector<std::string> flags = {scene, "--spp", "2"};
  std::vector<std::string> p;
  for (int k = 0; k < 3; ++k) {
    p.push_back((dir / ("part-" + std::to_string(k) + ".exr")).string());
    ASSERT_EQ(render(flags, {"--shard", std::to_string(k) + "/3", "-o", p.back()}).status, 0);
  }
  const std::string seed = (dir / "seed.exr").string(), plain = (dir / "plain.exr").string();
  ASSERT_EQ(render(flags, {"--shard", "1/3", "-o", seed, "--seed", "9"}).status, 0);
  ASSERT_EQ(render(flags, {"-o", plain, "--keep-state"}).status, 0);
  const std::string halves = (dir / "half-1.exr").string();
  ASSERT_EQ(render(flags, {"--shard", "1/2", "-o", halves}).status, 0);
  // The same shard under another name.
  const std::string twin = (dir / "twin.exr").string();
  fs::copy_file(p[0], twin);
  // A truncated file, and one whose state has samples outside its tiles.
  const std::string cut = (dir / "cut.exr").string();
  const std::string bytes = read_file(p[1]);
  std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  Image tampered = read_image(p[1]);
  const std::vector<uint8_t> mask = shard_pixel_mask(tampered.width, tampered.height, {1, 3});
  const size_t outside = size_t(std::find(mask.begin(), mask.end(), uint8_t(0)) - mask.begin());
  tampered.uint_planes[size_t(tampered.uint_channel("state.n"))][outside] = 2;
  const std::string bad_state = (dir / "bad-state.exr").string();
  write_image(tampered, bad_state);
  // A shard of the scene edited after the others were rendered.
  dir.write("mc.json", kMcScene + " ");
  const std::string edited = (dir / "edited.exr").string();
  ASSERT_EQ(render(flags, {"--shard", "1/3", "-o", edited}).status, 0);

  expect_merge_refused(dir, {p[0], p[2]}, "merge: shard 1/3 is missing");
  expect_merge_refused(dir, {p[0], p[1], p[2], twin}, twin + ": shard 0/3 overlaps " + p[0]);
  expect_merge_refused(dir, {p[0], seed, p[2]}, seed + ": header radiant:seed is '9', but " + p[0] + " has '0'");
  expect_merge_refused(dir, {p[0], edited, p[2]}, edited + ": header radiant:scene_digest is '");
  expect_merge_refused(dir, {p[0], halves, p[2]}, halves + ": header radiant:shard: 1/2 is one of 2 shards");
  expect_merge_refused(dir, {p[0], plain, p[2]}, plain + ": header radiant:shard: missing (not a shard");
  expect_merge_refused(dir, {p[0], cut, p[2]}, cut + ": ");
  expect_merge_refused(dir, {p[0], bad_state, p[2]}, bad_state + ": header radiant:shard: damaged: pixel");
  // The output is never one of the shards.
  const std::string before = read_file(p[0]);
  const RunResult self = run_radiant({"merge", p[0], p[1], p[2], "-o", p[0]});
  EXPECT_EQ(self.status, 2);
  EXPECT_NE(self.err.find("is the same file as a shard"), std::string::npos) << self.err;
  EXPECT_TRUE(read_file(p[0]) == before);
}

TEST(Shards, PartialWritesWhatIsThereAndNamesTheMissingTiles) {
  ScratchDir dir;
  const std::string scene = dir.write("mc.json", kMcScene).string();
  const std::string one = (dir / "one.exr").string(), a = (dir / "a.exr").string(), b = (dir / "b.exr").string();
  ASSERT_EQ(render({scene, "--spp", "3"}, {"-o", one}).status, 0);
  ASSERT_EQ(render({scene, "--spp", "3"}, {"--shard", "0/3", "-o", a}).status, 0);
  ASSERT_EQ(render({scene, "--spp", "3"}, {"--shard", "2/3", "-o", b}).status, 0);
  const std::string out = (dir / "partial.exr").string();
  const RunResult r = run_radiant({"merge", a, b, "-o", out, "--partial", "--quiet"});
  ASSERT_EQ(r.status, 0) << r.err;
  ASSERT_EQ(r.err_lines().size(), 1u) << r.err;
  EXPECT_NE(r.err.find("warning: merge: 1 of 3 shards missing (1/3): 4 of 12 16x16 tiles"), std::string::npos) << r.err;
  const Image merged = read_image(out), whole = read_image(one);
  EXPECT_EQ(merged.metadata.at("missing_shards"), "1/3");
  // The missing tiles are those of shard 1, and black; the others as in one process.
  const std::vector<int> owner = tile_shards(60, 40, 3);
  std::set<int> listed;
  std::istringstream ranges(merged.metadata.at("missing_tiles"));
  for (std::string range; std::getline(ranges, range, ',');) {
    const size_t dash = range.find('-');
    const int lo = std::stoi(range.substr(0, dash)), hi = dash == std::string::npos ? lo : std::stoi(range.substr(dash + 1));
    for (int t = lo; t <= hi; ++t) listed.insert(t);
  }
  std::set<int> lost;
  for (size_t t = 0; t < owner.size(); ++t)
    if (owner[t] == 1) lost.insert(int(t));
  EXPECT_EQ(listed, lost) << merged.metadata.at("missing_tiles");
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 60; ++x) {
      const bool lost = owner[size_t(y / 16) * 4 + size_t(x / 16)] == 1;
      const float expected = lost ? 0.0f : whole.at(1, x, y);
      ASSERT_EQ(merged.at(1, x, y), expected) << x << "," << y;
    }
}

TEST(Shards, ShardFlagMistakesAreBadInput) {
  ScratchDir dir;
  const std::string scene = dir.write("mc.json", kMcScene).string();
  const std::string part = (dir / "p.exr").string();
  const std::pair<std::vector<std::string>, std::string> cases[] = {
      {{"--shard", "3/3"}, "--shard: expected K/N with 0 <= K < N"},
      {{"--shard", "1/3", "--target-error", "0.05"}, "--shard: cannot be combined with --target-error"},
      {{"--shard", "1/3", "-o", (dir / "p.png").string()}, "a shard keeps its state, so it must be an EXR"},
  };
  for (const auto& c : cases) {
    const RunResult r = render({scene}, with(c.first, {"--spp", "2"}));
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find(c.second), std::string::npos) << r.err;
  }
  ASSERT_EQ(render({scene, "--spp", "2"}, {"--shard", "1/3", "-o", part}).status, 0);
  const RunResult r = run_radiant({"render", "--resume", part, "--shard", "0/3", "--spp", "4"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--shard: cannot change when resuming"), std::string::npos) << r.err;
  // Nothing but the one shard.
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"mc.json", "p.exr"}));
}

TEST(Shards, TilesAreDealtInZOrderBalancedAndEachToOneShard) {
  // 8x8 tiles: each aligned 2x2 block holds one tile of each of 4 shards.
  const std::vector<int> four = tile_shards(128, 128, 4);
  for (int by = 0; by < 8; by += 2)
    for (int bx = 0; bx < 8; bx += 2) {
      std::set<int> seen;
      for (int t : {by * 8 + bx, by * 8 + bx + 1, (by + 1) * 8 + bx, (by + 1) * 8 + bx + 1}) seen.insert(four[size_t(t)]);
      EXPECT_EQ(seen.size(), 4u) << bx << "," << by;
    }
  // Any size and count: the masks partition the pixels, tile counts within one.
  for (const int n : {1, 2, 3, 5, 7}) {
    const std::vector<int> owner = tile_shards(1000, 300, n);
    std::vector<int> counts(size_t(n), 0);
    for (int s : owner) ++counts[size_t(s)];
    EXPECT_LE(*std::max_element(counts.begin(), counts.end()) - *std::min_element(counts.begin(), counts.end()), 1);
    std::vector<int> holders(size_t(1000) * 300, 0);
    for (int k = 0; k < n; ++k) {
      const std::vector<uint8_t> mask = shard_pixel_mask(1000, 300, {k, n});
      for (size_t i = 0; i < mask.size(); ++i) holders[i] += mask[i];
    }
    EXPECT_TRUE(std::all_of(holders.begin(), holders.end(), [](int h) { return h == 1; })) << n;
  }
}

TEST(Shards, TheRenderLoopPlansOnlyTheShardsPixels) {
  const Scene scene = scene_from_json(kMcScene);
  RenderOptions o;
  o.spp = 5;
  Film film(60, 40, {}, effective_replicates(o.sampler, o.replicates));
  const std::vector<uint8_t> mask = shard_pixel_mask(60, 40, {2, 3});
  film.hold_only(mask);
  const RenderResult r = render_film(scene, o, std::move(film));
  for (size_t i = 0; i < mask.size(); ++i) ASSERT_EQ(r.film.pixel(i).radiance.n, mask[i] ? 5u : 0u) << i;
  EXPECT_EQ(r.film.min_samples(), 5u);
  EXPECT_EQ(r.stats.camera_samples, 5u * uint64_t(std::count(mask.begin(), mask.end(), uint8_t(1))));
}

}  // namespace
}  // namespace radiant::test
