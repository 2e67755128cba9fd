// Bad OBJ, MTL and image files (scenes/errors/meshes/, scenes/errors/images/)
// and the memory budget (include/radiant/memory_budget.h): each file, put in
// a scene that is otherwise fine, gives exit status 2 and one line naming the
// scene, its field, the bad file and, where known, the line in it
// (docs/bad_input.md). Bad scene JSON and flags: scene_errors_test.cpp.
#include "app/bad_input.h"
#include "app/binary_runner.h"

#include <radiant/error.h>
#include <radiant/film.h>
#include <radiant/image_io.h>
#include <radiant/memory_budget.h>
#include <radiant/scene.h>
#include <radiant/scene_file.h>
#include <radiant/scene_loader.h>

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <set>
#include <string>
#include <tuple>
#include <vector>

namespace radiant::test {
namespace {

struct BadFile {
  const char* file;   // under scenes/errors/meshes/ or scenes/errors/images/
  bool binary;        // also run through the binary (~0.4 s each)
  const char* named;  // the file the message names: `file`, or the MTL it uses
  const char* what;   // what the message must say after that file's name
};

const std::vector<BadFile> kBadObjFiles = {
    // Truncated, and malformed text.
    {"truncated_face.obj", true, "truncated_face.obj", ": line 7: f: a face needs at least 3 vertices, got 2"},
    {"truncated_vertex.obj", false, "truncated_vertex.obj", ": line 6: v: expected x y z, got 2 values"},
    {"malformed_number.obj", false, "malformed_number.obj", ": line 3: v: '1x' is not a number"},
    {"malformed_face.obj", false, "malformed_face.obj", ": line 5: f: malformed vertex reference '1/'"},
    // NaN, Inf and numbers beyond float range.
    {"nan_vertex.obj", true, "nan_vertex.obj", ": line 2: v: 'nan' is not a finite number"},
    {"inf_vertex.obj", false, "inf_vertex.obj", ": line 2: v: 'inf' is not a finite number"},
    {"overflow_vertex.obj", false, "overflow_vertex.obj", ": line 2: v: 1e39 overflows a float"},
    {"nan_normal.obj", false, "nan_normal.obj", ": line 5: vn: 'nan' is not a finite number"},
    // Indices out of range: positive, negative (relative), zero, beyond int.
    {"normal_index_out_of_range.obj", true, "normal_index_out_of_range.obj",
     ": line 6: f: normal index 5 out of range (1 normals)"},
    {"texcoord_index_out_of_range.obj", false, "texcoord_index_out_of_range.obj",
     ": line 6: f: texture coordinate index 9 out of range (1 texture coordinates)"},
    {"index_negative.obj", false, "index_negative.obj",
     ": line 5: f: vertex index -9 out of range (3 vertices before this line)"},
    {"index_zero.obj", false, "index_zero.obj", ": line 5: f: vertex index 0 (indices start at 1)"},
    {"index_overflow.obj", false, "index_overflow.obj", ": line 5: f: vertex index 99999999999 out of range"},
    // Empty meshes.
    {"no_faces.obj", true, "no_faces.obj", ": the OBJ has no faces"},
    {"empty.obj", false, "empty.obj", ": the OBJ has no faces"},
    {"faces_without_vertices.obj", false, "faces_without_vertices.obj",
     ": line 2: f: vertex index 1 out of range (0 vertices)"},
    // Materials: a missing MTL, an unknown name, bad values in the MTL.
    {"missing_mtl.obj", true, "missing_mtl.obj", ": line 2: mtllib: MTL file not found: "},
    {"usemtl_unknown.obj", false, "usemtl_unknown.obj", ": line 6: usemtl: no material 'blue' in the MTL"},
    {"kd_nan.obj", false, "kd_nan.mtl", ": line 3: Kd: 'nan' is not a finite number"},
    {"kd_truncated.obj", false, "kd_truncated.mtl", ": line 3: Kd: expected 3 numbers (r g b), got 2 values"},
    {"ke_negative.obj", false, "ke_negative.mtl", ": line 4: Ke: components must not be negative, got -1"},
    {"ns_negative.obj", false, "ns_negative.mtl", ": line 5: Ns: the exponent must not be negative, got -5"},
};

// Bad only as what the scene makes of them; checked through the scene files
// that use them (scene_errors_test.cpp).
const std::set<std::string> kObjFilesCoveredByScenes = {
    "garbage.obj",            // broken_obj_garbage.json
    "index_out_of_range.obj",  // broken_obj_index.json
    "emitter_zero_area.obj",  // obj_emitter_zero_area.json
    "emitter_zero_area.mtl",
    "zero_area.obj",  // mesh_light_zero_area.json (fine as a shape, not as a light)
    "usemtl_unknown.mtl",  // a good MTL; usemtl_unknown.obj asks it for a material it lacks
};

const std::vector<BadFile> kBadImages = {
    {"truncated.exr", true, "truncated.exr", ": cannot read the image: "},
    {"truncated.hdr", false, "truncated.hdr", ": cannot read the image: "},
    {"nan_pixel.exr", true, "nan_pixel.exr", ": pixel (5, 1) is not finite"},
    {"inf_pixel.exr", false, "inf_pixel.exr", ": pixel (3, 2) is not finite"},
    {"nan_pixel.pfm", false, "nan_pixel.pfm", ": pixel (5, 2) is not finite"},
    {"negative_pixel.exr", false, "negative_pixel.exr", ": pixel (6, 0) is negative"},
    {"zero_size.pfm", true, "zero_size.pfm", ": empty image (0x0, 3 channels)"},
    {"zero_size.hdr", false, "zero_size.hdr", ": empty image (0x0, 3 channels)"},
    {"text.exr", true, "text.exr", ": cannot read the image: "},
    {"empty.exr", false, "empty.exr", ": cannot read the image: "},
    {"no_color_channels.exr", false, "no_color_channels.exr", ": the image has no R, G, B or Y channel"},
    {"huge_header.hdr", true, "huge_header.hdr",
     ": 100000x100000 pixels of 3 channels needs 224 GiB, more than the "},
};

std::string mesh_path(const std::string& name) { return source_path("scenes/errors/meshes/" + name).string(); }
std::string image_path(const std::string& name) { return source_path("scenes/errors/images/" + name).string(); }

std::string mesh_shape(const std::string& path) { return R"({"type": "mesh", "file": ")" + path + R"("})"; }
std::string environment(const std::string& path) { return R"({"type": "environment", "file": ")" + path + R"("})"; }
const char* kSphere = R"({"type": "sphere", "center": [0, 1, 0], "radius": 0.5, "material": "white"})";
const char* kPointLight = R"({"type": "point", "position": [0, 2, 2], "intensity": 1})";

// Each case in a scene of its own; the scene's directory must stay as it was.
void check_all(const std::vector<BadFile>& cases, bool through_binary, const char* field,
               std::string (*path_of)(const std::string&), bool as_light) {
  size_t runs = 0;
  for (const BadFile& c : cases) {
    if (through_binary && !c.binary) continue;
    ScratchDir dir;
    const std::string file = path_of(c.file);
    const std::string scene = as_light ? write_scene_with(dir, "scene.json", kSphere, environment(file))
                                       : write_scene_with(dir, "scene.json", mesh_shape(file), kPointLight);
    const std::vector<std::string> must = {scene + ": " + field + ": " + path_of(c.named) + c.what};
    if (through_binary) {
      expect_bad_input({"render", scene}, must);
      ++runs;
    } else {
      expect_library_rejects(scene, must);
    }
    EXPECT_EQ(dir.entries(), std::vector<std::string>{"scene.json"});
  }
  if (through_binary) EXPECT_GE(runs, 5u);
}

TEST(BadInput, BadObjAndMtlFilesExitTwoWithOneLineNamingFileAndLine) {
  check_all(kBadObjFiles, true, "shapes[0].file", mesh_path, false);
}

TEST(BadInput, EveryBadObjOrMtlFileIsAnInputErrorNamingFileAndLine) {
  ASSERT_GE(kBadObjFiles.size(), 20u);
  check_all(kBadObjFiles, false, "shapes[0].file", mesh_path, false);
}

TEST(BadInput, BadImagesExitTwoWithOneLineNamingTheFile) {
  check_all(kBadImages, true, "lights[0].file", image_path, true);
}

TEST(BadInput, EveryBadImageIsAnInputErrorNamingTheFile) {
  ASSERT_GE(kBadImages.size(), 10u);
  check_all(kBadImages, false, "lights[0].file", image_path, true);
  // read_image() itself names the file, whoever calls it.
  for (const char* name : {"truncated.exr", "text.exr", "zero_size.pfm", "huge_header.hdr"}) {
    try {
      read_image(image_path(name));
      ADD_FAILURE() << name << " read";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind(image_path(name) + ": ", 0), 0u) << e.what();
    }
  }
}

TEST(BadInput, EveryFileUnderScenesErrorsMeshesAndImagesIsCovered) {
  std::set<std::string> meshes = kObjFilesCoveredByScenes, images;
  for (const BadFile& c : kBadObjFiles) {
    EXPECT_TRUE(meshes.insert(c.file).second) << "twice: " << c.file;
    meshes.insert(c.named);
  }
  for (const BadFile& c : kBadImages) EXPECT_TRUE(images.insert(c.file).second) << "twice: " << c.file;
  for (const auto& e : std::filesystem::directory_iterator(source_path("scenes/errors/meshes"))) {
    EXPECT_TRUE(meshes.count(e.path().filename().string())) << e.path();
  }
  for (const auto& e : std::filesystem::directory_iterator(source_path("scenes/errors/images"))) {
    EXPECT_TRUE(images.count(e.path().filename().string())) << e.path();
  }
}

TEST(BadInput, TheSameScenesWithGoodFilesLoad) {
  // The harness above on good files must not report an error, or it proves
  // nothing: the same scenes around a good OBJ (with an MTL) and a good map.
  ScratchDir dir;
  dir.write("good.mtl", "newmtl red\nKd 0.8 0.1 0.1\nKe 0 0 0\nNs 10\n");
  const std::string obj =
      dir.write("good.obj", "mtllib good.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nvt 0 0\nusemtl red\n"
                            "f 1/1/1 2/1/1 3/1/1\nf -3//1 -2//1 -1//1\n")
          .string();
  const std::string map = source_path("scenes/envmaps/upper_half_32x16.exr").string();
  for (const std::string& scene : {write_scene_with(dir, "mesh.json", mesh_shape(obj), kPointLight),
                                   write_scene_with(dir, "env.json", kSphere, environment(map))}) {
    SCOPED_TRACE(scene);
    EXPECT_NO_THROW({
      SceneDescription desc = parse_scene_file(scene);
      const Scene built = build_scene(desc);
      check_render_memory(built.camera.width(), built.camera.height(), 0, scene + ": camera.resolution");
    });
  }
}

TEST(BadInput, UnreadableObjAndImageFilesExitTwo) {
  // Mode 000 stops everyone but root, who reads it anyway.
  if (::geteuid() == 0) GTEST_SKIP() << "running as root: a mode-000 file is readable";
  ScratchDir dir;
  const std::string obj = dir.write("locked.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n").string();
  std::filesystem::copy_file(source_path("scenes/envmaps/upper_half_32x16.exr"), dir / "locked.exr");
  const std::string image = (dir / "locked.exr").string();
  for (const std::string& f : {obj, image}) std::filesystem::permissions(f, std::filesystem::perms::none);
  const std::string mesh_scene = write_scene_with(dir, "mesh.json", mesh_shape(obj), kPointLight);
  expect_bad_input({"render", mesh_scene}, {mesh_scene + ": shapes[0].file: " + obj + ": cannot open"});
  const std::string env_scene = write_scene_with(dir, "env.json", kSphere, environment(image));
  expect_library_rejects(env_scene, {env_scene + ": lights[0].file: " + image + ": cannot read the image"});
}

TEST(BadInput, HeldBackWarningsDoNotAddASecondLine) {
  // An MTL whose Ks reflects more than it receives is scaled down with a
  // warning; when the scene then fails, the error must be the only line.
  ScratchDir dir;
  dir.write("hot.mtl", "newmtl hot\nKd 0.9 0.9 0.9\nKs 0.9 0.9 0.9\nNs 10\n");
  const std::string obj = dir.write("hot.obj", "mtllib hot.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl hot\nf 1 2 3\n").string();
  const std::string scene = write_scene_with(dir, "scene.json", mesh_shape(obj),
                                             R"({"type": "point", "position": [0, 2, 2], "intensity": -1})");
  expect_bad_input({"render", scene}, {scene + ": lights[0].intensity"});
  // The same scene with a good light: building keeps the warning in the
  // scene and prints nothing; the caller prints it once its own checks (the
  // memory budget) have passed.
  const std::string good = write_scene_with(dir, "good.json", mesh_shape(obj), kPointLight);
  testing::internal::CaptureStderr();
  const Scene built = build_scene(parse_scene_file(good));
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
  ASSERT_EQ(built.warnings.size(), 1u);
  testing::internal::CaptureStderr();
  print_warnings(built);
  const std::string err = testing::internal::GetCapturedStderr();
  ASSERT_EQ(err.rfind("warning: ", 0), 0u) << err;
  EXPECT_EQ(check_place(err.substr(9), good).rfind(good + ": shapes[0].file: material \"hot\": ", 0), 0u) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
}

// --- the memory budget ------------------------------------------------------

uint64_t per_pixel(int aov_channels) {
  return kAccumulatorBytesPerPixel + kCheckpointBytesPerPixel + 2 * kBytesPerOutputChannel * (3 + aov_channels);
}

TEST(MemoryBudget, RenderBytesArePixelsTimesThePerPixelBudget) {
  EXPECT_EQ(per_pixel(0), 288u);  // the figures of memory_budget.h: 136 + 128 + 2 * 4 * 3
  EXPECT_EQ(kAccumulatorBytesPerPixel, sizeof(PixelState) + sizeof(PixelExtras));
  for (const auto& [w, h, aov] : {std::tuple{1, 1, 0}, {640, 480, 0}, {1920, 1080, 10}, {32768, 32768, 3}}) {
    EXPECT_EQ(render_memory_bytes(w, h, aov), uint64_t(w) * uint64_t(h) * per_pixel(aov)) << w << "x" << h;
  }
  EXPECT_EQ(render_memory_bytes(0, 100, 0), 0u);
  EXPECT_EQ(render_memory_bytes(-5, 100, 0), 0u);
  EXPECT_EQ(render_memory_bytes(10, 10, -3), 100 * per_pixel(0));
  // 8 replicates add 8 RGB double sums, in the film and in the checkpoint.
  EXPECT_EQ(render_memory_bytes(10, 10, 0, 8), 100 * (per_pixel(0) + 8 * 48));
  EXPECT_EQ(render_memory_bytes(10, 10, 0, 1), 100 * per_pixel(0));
}

TEST(MemoryBudget, ProductsThatDoNotFitSaturate) {
  EXPECT_EQ(render_memory_bytes(INT_MAX, INT_MAX, INT_MAX), UINT64_MAX);
  // 2^31 * 2^31 pixels fit in 64 bits; times 288 bytes they do not.
  EXPECT_EQ(render_memory_bytes(INT_MAX, INT_MAX, 0), UINT64_MAX);
  // Just below: exact.
  EXPECT_EQ(render_memory_bytes(1 << 20, 1 << 20, 0), (uint64_t(1) << 40) * per_pixel(0));
}

TEST(MemoryBudget, AvailableMemoryIsPositiveAndAtMostThePhysicalMemory) {
  const uint64_t available = available_memory_bytes();
  EXPECT_GT(available, 0u);
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGESIZE);
  if (pages > 0 && page > 0) EXPECT_LE(available, uint64_t(pages) * uint64_t(page));
}

TEST(MemoryBudget, ARenderThatDoesNotFitIsAnInputErrorNamingTheField) {
  const uint64_t available = available_memory_bytes();
  // A square render needing about half of what is free fits; one needing
  // twice as much does not.
  const auto side_for = [](double bytes) { return int(std::ceil(std::sqrt(bytes / double(per_pixel(0))))); };
  const int fits = side_for(0.5 * double(available)), too_big = side_for(2.0 * double(available));
  ASSERT_LT(too_big, INT_MAX / 2);
  EXPECT_NO_THROW(check_render_memory(fits, fits, 0, "scene.json: camera.resolution"));
  EXPECT_NO_THROW(check_render_memory(8, 8, 12, "--resolution"));
  try {
    check_render_memory(too_big, too_big, 0, "scene.json: camera.resolution");
    ADD_FAILURE() << too_big << "x" << too_big << " fits in " << available << " bytes";
  } catch (const InputError& e) {
    const std::string what = e.what(), size = std::to_string(too_big);
    EXPECT_EQ(what.rfind("scene.json: camera.resolution: " + size + "x" + size + " pixels need ", 0), 0u) << what;
    EXPECT_NE(what.find(" GiB, more than the "), std::string::npos) << what;
    EXPECT_NE(what.find(" GiB of memory available"), std::string::npos) << what;
  }
  // AOV channels count: a size that fits without them need not with them.
  const int edge = fits;  // 200 AOV channels: 7.5 times the bytes per pixel
  EXPECT_NO_THROW(check_render_memory(edge, edge, 0, "--resolution"));
  EXPECT_THROW(check_render_memory(edge, edge, 200, "--resolution"), InputError);
}

TEST(MemoryBudget, AHeaderClaimingMorePixelsThanFitIsAnInputError) {
  EXPECT_NO_THROW(check_allocation(1024, "a small image", "x.exr"));
  try {
    check_allocation(UINT64_MAX, "100000x100000 pixels of 3 channels", "x.hdr");
    ADD_FAILURE() << "UINT64_MAX bytes fit";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("x.hdr: 100000x100000 pixels of 3 channels needs ", 0), 0u) << e.what();
  }
}

}  // namespace
}  // namespace radiant::test
