// Bad scene files and flags (SPEC.md "Exit status", docs/bad_input.md): every
// case exits with status 2, prints exactly one line on stderr naming the file
// and the field, and leaves no output file and no temporary file behind.
// Bad OBJ, MTL and image files: bad_input_test.cpp.
#include "app/bad_input.h"
#include "app/binary_runner.h"

#include <radiant/error.h>
#include <radiant/render.h>
#include <radiant/scene.h>
#include <radiant/scene_file.h>

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <set>
#include <string>
#include <vector>

namespace radiant::test {
namespace {

// A scene that renders, so that flag errors are the only thing wrong.
constexpr const char* kValidScene = R"({
  "camera": {"position": [0, 1, 3], "look_at": [0, 1, 0], "resolution": [8, 8]},
  "materials": {"white": {"type": "lambert", "albedo": 0.8}},
  "shapes": [{"type": "sphere", "center": [0, 1, 0], "radius": 0.5, "material": "white"}],
  "lights": [{"type": "point", "position": [0, 2, 2], "intensity": 1}],
  "render": {"spp": 2}
})";

struct BadScene {
  const char* file;   // under scenes/errors/
  bool binary;        // also run through the binary (each run costs ~0.4 s of loading)
  const char* field;  // the JSON path (and more) the message must name
  const char* detail = "";  // and, for a file the scene names, what it says after that file's path
};

// One file per mistake; the first line of each says what is wrong with it
// (docs/bad_input.md lists them by kind). About one per kind goes through
// the binary; every one goes through the library calls.
const std::vector<BadScene> kBadScenes = {
    // Syntax, truncation, NaN and Inf (JSON has no literal for them).
    {"malformed_json.json", true, "camera.position: malformed JSON at line 3, column"},
    {"unterminated_comment.json", false, "malformed JSON at line 9"},
    {"truncated.json", true, "shapes[0].radius: malformed JSON at line 5"},
    {"empty.json", false, "malformed JSON at line 1, column 1"},
    {"invalid_utf8.json", false, "materials: malformed JSON at line 4"},
    {"nul_byte.json", true, "malformed JSON at line 8, column 1: a NUL byte"},
    {"nul_in_comment.json", false, "malformed JSON at line 1, column 89: a NUL byte"},
    {"not_an_object.json", false, "must be a JSON object"},
    {"nan.json", true, "shapes[0].radius: malformed JSON"},
    {"inf_literal.json", false, "lights[0].intensity: malformed JSON"},
    {"deep_nesting.json", false, "camera.notes[0][0]"},
    {"duplicate_key.json", false, "shapes[0].radius: duplicate key"},
    // Huge numbers: beyond double (1e999) or beyond float (1e39).
    {"overflow.json", true, "lights[0].intensity: malformed JSON"},
    {"radius_1e39.json", true, "shapes[0].radius: number 1e+39 is out of range"},
    {"position_1e39.json", false, "lights[0].position: number 1e+39 is out of range"},
    {"intensity_1e39.json", false, "lights[0].intensity: number 1e+39 is out of range"},
    {"albedo_1e39.json", false, "materials.white.albedo: number 1e+39 is out of range"},
    {"camera_position_1e39.json", false, "camera.position: number -1e+39 is out of range"},
    {"look_at_too_far.json", false, "camera.look_at: too far"},
    // Structure, names and wrong types.
    {"unknown_top_level_key.json", true, "lightz: unknown field"},
    {"unknown_light_key.json", false, "lights[0].radius: unknown field"},
    {"unknown_render_key.json", false, "render.sample_count: unknown field"},
    {"wrong_type.json", true, "shapes[0].radius: expected a number"},
    {"string_nan.json", false, "shapes[0].radius: expected a number, got string"},
    {"wrong_type_bool.json", false, "render.shadows: expected true or false"},
    {"short_vector.json", false, "lights[0].position"},
    {"missing_camera.json", true, "camera: missing"},
    {"camera_not_object.json", false, "camera: expected an object"},
    {"light_not_object.json", false, "lights[0]: expected an object"},
    {"shapes_not_array.json", false, "shapes: expected an array"},
    {"shape_without_type.json", false, "shapes[0].type"},
    {"unknown_material_name.json", true, "shapes[0].material: unknown material \"chrome\""},
    {"unknown_material_type.json", false, "materials.white: unknown material type \"marble\""},
    {"unknown_light_type.json", false, "lights[0]: unknown light type \"laser\""},
    {"unknown_shape_type.json", false, "shapes[0]: unknown shape type \"torus\""},
    {"unknown_camera_type.json", false, "camera.type"},
    {"ortho_with_fov.json", false, "camera.fov_y: only applies to a perspective camera"},
    {"unknown_estimator.json", false, "render.estimator: unknown estimator 'magic'"},
    {"bad_phong_variant.json", false, "materials.white.variant"},
    {"point_falloff.json", false, "lights[0].falloff"},
    {"bad_ambient.json", false, "ambient"},
    // Missing and unreadable files (what is wrong inside OBJ, MTL and image
    // files: bad_input_test.cpp).
    {"missing_obj.json", true, "shapes[0].file: file not found"},
    {"missing_envmap.json", true, "lights[0].file: file not found: ", "/images/does_not_exist.exr"},
    {"obj_is_directory.json", false, "shapes[0].file: ", "/meshes is a directory"},
    {"envmap_is_directory.json", false, "lights[0].file: ", "/images is a directory"},
    {"broken_obj_garbage.json", false, "shapes[0].file: ", "/meshes/garbage.obj: line 3: v: 'one' is not a number"},
    {"broken_obj_index.json", true, "shapes[0].file: ", "/meshes/index_out_of_range.obj: line 5: f: vertex index 7"},
    // Negative, zero and out-of-range values.
    {"negative_radius.json", true, "shapes[0].radius: must be positive"},
    {"sphere_radius_zero.json", false, "shapes[0].radius: must be positive, got 0"},
    {"negative_intensity.json", false, "lights[0].intensity"},
    {"albedo_above_one.json", false, "materials.white.albedo"},
    {"phong_negative_exponent.json", false, "materials.white.exponent: must not be negative"},
    {"env_negative_scale.json", false, "lights[0].scale: must not be negative, got -1"},
    {"env_scale_overflow.json", false, "lights[0].scale: overflows"},
    {"fov_zero.json", false, "camera.fov_y"},
    {"fov_negative.json", false, "camera.fov_y: must be positive, got -30"},
    {"fov_180.json", false, "camera.fov_y"},
    {"ortho_height_zero.json", false, "camera.height: must be positive, got 0"},
    {"spot_falloff.json", false, "lights[0].falloff_start"},
    {"spot_cone_zero.json", false, "lights[0].cone_angle: must be positive, got 0"},
    {"bad_tessellation.json", false, "shapes[0].tessellation"},
    // Degenerate shapes and zero-area lights.
    {"quad_parallel_edges.json", false, "shapes[0].edge_v"},
    {"quad_zero_edge.json", false, "shapes[0].edge_u: the quad's edge has zero length"},
    {"quad_tiny_edges.json", false, "shapes[0].edge_u: the quad's edge length 1e-20 is out of float range"},
    {"quad_light_parallel.json", false, "lights[0].edge_v: the quad's edges are zero or parallel"},
    {"quad_light_zero_edge.json", false, "lights[0].edge_v: the quad's edge has zero length"},
    {"quad_light_tiny_edges.json", true, "lights[0].edge_u: the quad's edge length 1e-20 is out of float range"},
    {"quad_light_huge_edges.json", false, "lights[0].edge_u: the quad's edge length 1e+20 is out of float range"},
    {"sphere_light_radius_zero.json", false, "lights[0].radius: must be positive, got 0"},
    {"sphere_light_tiny_intensity.json", false, "lights[0].radius: too small for the given intensity"},
    {"mesh_light_zero_area.json", false, "lights[0].file: the mesh light has no area"},
    {"obj_emitter_zero_area.json", true, "shapes[0].file: ", "/meshes/emitter_zero_area.obj: the faces with an emitting"},
    // Directions that cannot be normalised; a camera that cannot look.
    {"zero_direction.json", true, "lights[0].direction: direction has zero length"},
    {"spot_zero_direction.json", false, "lights[0].direction: direction has zero length"},
    {"tiny_direction.json", true, "lights[0].direction: direction is too short to normalise"},
    {"tangent_zero.json", false, "shapes[0].tangent: direction has zero length"},
    {"up_zero.json", false, "camera.up: direction has zero length"},
    {"up_parallel.json", false, "camera.up"},
    {"look_at_position.json", false, "camera.look_at"},
    // Absurd resolutions and sample counts.
    {"bad_resolution.json", true, "camera.resolution"},
    {"resolution_not_integers.json", false, "camera.resolution"},
    {"resolution_1e12.json", false, "camera.resolution: expected an array of integers"},
    {"resolution_int_overflow.json", false, "camera.resolution: integer out of range"},
    {"resolution_100000.json", false, "camera.resolution: width and height must lie in [1, 32768]"},
    {"resolution_memory.json", true, "camera.resolution: 32768x32768 pixels need"},
    {"zero_spp.json", false, "render.spp"},
    {"spp_1e12.json", false, "render.spp: expected an integer"},
    {"spp_int_overflow.json", true, "render.spp: integer out of range"},
    {"spp_above_limit.json", false, "render.spp: must lie in [1, 16777216]"},
    {"light_samples_huge.json", false, "render.light_samples: must lie in [0, 4096]"},
};

// The names of the files in a directory, sorted.
std::vector<std::string> listing(const std::filesystem::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

TEST(SceneErrors, BadSceneFilesExitTwoWithOneLineNamingFileAndField) {
  // Starting the binary loads some 260 shared libraries (OpenImageIO's), so
  // about one file of each kind goes through it; the test below checks every
  // file's message through the same library calls.
  const auto before = listing(source_path("scenes/errors"));
  size_t through_binary = 0;
  for (const BadScene& c : kBadScenes) {
    if (!c.binary) continue;
    ++through_binary;
    const std::string scene = source_path("scenes/errors/" + std::string(c.file)).string();
    expect_bad_input({"render", scene}, {scene, c.field, c.detail});
  }
  EXPECT_GE(through_binary, 15u);
  // Nothing written beside the scenes either (no temporary, no default output).
  EXPECT_EQ(listing(source_path("scenes/errors")), before);
}

TEST(SceneErrors, EveryBadSceneFileIsAnInputErrorNamingFileAndField) {
  ASSERT_GE(kBadScenes.size(), 85u);
  for (const BadScene& c : kBadScenes) {
    expect_library_rejects(source_path("scenes/errors/" + std::string(c.file)).string(), {c.field, c.detail});
  }
}

TEST(SceneErrors, EveryFileUnderScenesErrorsIsCovered) {
  // A new file under scenes/errors/ must get an entry above.
  std::set<std::string> names;
  for (const BadScene& c : kBadScenes) EXPECT_TRUE(names.insert(c.file).second) << "twice: " << c.file;
  for (const auto& e : std::filesystem::directory_iterator(source_path("scenes/errors"))) {
    if (e.path().extension() != ".json") continue;
    EXPECT_TRUE(names.count(e.path().filename().string())) << e.path();
  }
}

TEST(SceneErrors, BadFlagsExitTwoWithOneLineNamingTheFlag) {
  ScratchDir scenes;
  const std::string scene = scenes.write("valid.json", kValidScene).string();
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--spp", "many"}, "--spp"},
      {{"--spp", "0"}, "--spp"},
      {{"--fast"}, "unknown option '--fast'"},
      {{"--aov", "albedo,colour"}, "--aov: unknown AOV 'colour'"},
      {{"--estimator", "magic"}, "--estimator: unknown estimator"},
      {{"--shading", "gooraud"}, "--shading"},
      {{"--resolution", "0", "10"}, "--resolution"},
      {{"--threads", "-1"}, "--threads"},
      {{"--exposure", "nan"}, "--exposure"},
      // Absurd sizes: 10^11 samples per pixel; a film of some 250 GiB.
      {{"--spp", "99999999999"}, "--spp: expected an integer in [1, 16777216]"},
      {{"--resolution", "32768", "32768"}, "--resolution: 32768x32768 pixels need"},
  };
  for (const auto& [flags, field] : cases) {
    std::vector<std::string> args = {"render", scene};
    args.insert(args.end(), flags.begin(), flags.end());
    expect_bad_input(args, {field});
  }
}

TEST(SceneErrors, BadOutputPathsAndCommandsExitTwo) {
  ScratchDir scenes;
  const std::string scene = scenes.write("valid.json", kValidScene).string();
  ScratchDir dir;
  const std::string missing_dir = (dir / "no" / "such" / "dir.exr").string();
  expect_bad_input({"render", scene, "-o", missing_dir}, {"-o", "does not exist"}, false);
  expect_bad_input({"render", scene, "-o", (dir / "out.xyz").string()}, {"-o", ".xyz"}, false);
  expect_bad_input({"render", scene, "-o"}, {"-o: missing value"}, false);
  expect_bad_input({"render", scene, "-o", (dir / "a.exr").string(), "--preview", (dir / "a.webpx").string()},
                   {"--preview"}, false);
  expect_bad_input({"render"}, {"missing SCENE.json"}, false);
  expect_bad_input({"paint", scene}, {"unknown command 'paint'"}, false);
  EXPECT_TRUE(dir.entries().empty());
}

TEST(SceneErrors, MissingOrUnreadableSceneFileExitsTwo) {
  ScratchDir dir;
  const std::string missing = (dir / "nowhere.json").string();
  expect_bad_input({"render", missing}, {missing, "not found"});
  const std::string folder = (dir / "folder.json").string();
  std::filesystem::create_directory(folder);
  try {
    parse_scene_file(folder);
    ADD_FAILURE() << "a directory parsed as a scene";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(folder + ": ", 0), 0u) << e.what();
  }
  // An image given as the scene.
  const std::string image = source_path("scenes/errors/images/nan_pixel.exr").string();
  expect_bad_input({"render", image}, {image, "malformed JSON at line 1"});
}

TEST(SceneErrors, ASceneNested100000DeepIsAnInputErrorNotACrash) {
  // Parsed and copied as it was, 100000 levels overflowed the stack (a
  // segmentation fault); deep_nesting.json is the small version.
  ScratchDir dir;
  const int depth = 100000;
  const std::string text = R"({"camera": {"position": [0, 1, 3], "notes": )" + std::string(depth, '[') +
                           std::string(depth, ']') + "}}";
  expect_library_rejects(dir.write("deep.json", text).string(), {"camera.notes[0]", "nested deeper than 256 levels"});
}

TEST(SceneErrors, UnreadableSceneFileExitsTwo) {
  // Mode 000 stops everyone but root, who reads it anyway.
  if (::geteuid() == 0) GTEST_SKIP() << "running as root: a mode-000 file is readable";
  ScratchDir dir;
  const std::string scene = dir.write("locked.json", kValidScene).string();
  std::filesystem::permissions(scene, std::filesystem::perms::none);
  expect_bad_input({"render", scene}, {scene, "cannot open the scene file: Permission denied"});
}

TEST(SceneErrors, TheHarnessSeesASuccessfulRender) {
  // The same checks on a valid scene must fail, or the tests above prove nothing.
  ScratchDir scenes;
  const std::string scene = scenes.write("valid.json", kValidScene).string();
  ScratchDir dir;
  const RunResult r = run_radiant({"render", scene, "-o", (dir / "out.exr").string(), "--preview",
                                   (dir / "out.png").string(), "--stats-json", (dir / "stats.json").string(),
                                   "--quiet"});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"out.exr", "out.png", "stats.json"}));
}

TEST(SceneErrors, HelpPrintsUsageOnStdoutAndExitsZero) {
  const RunResult r = run_radiant({"render", "--help"});
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("usage: radiant render SCENE.json"), std::string::npos);
  EXPECT_TRUE(r.err.empty());
}

}  // namespace
}  // namespace radiant::test
