// Bad input through the real binary (SPEC.md "Exit status"): every case exits
// with status 2, prints exactly one line on stderr naming the file and the
// field, and leaves no output file and no temporary file behind.
#include "app/binary_runner.h"

#include <radiant/error.h>
#include <radiant/render.h>
#include <radiant/scene.h>
#include <radiant/scene_file.h>

#include <gtest/gtest.h>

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
  const char* field;  // the JSON path the message must name
};

// One file per mistake; the first line of each says what is wrong with it.
const std::vector<BadScene> kBadScenes = {
    {"malformed_json.json", true, "camera.position: malformed JSON at line 3, column"},
    {"unterminated_comment.json", true, "malformed JSON at line 9"},
    {"not_an_object.json", false, "must be a JSON object"},
    {"nan.json", true, "shapes[0].radius: malformed JSON"},
    {"overflow.json", true, "lights[0].intensity: malformed JSON"},
    {"unknown_top_level_key.json", true, "lightz: unknown field"},
    {"unknown_light_key.json", true, "lights[0].radius: unknown field"},
    {"unknown_render_key.json", false, "render.sample_count: unknown field"},
    {"wrong_type.json", true, "shapes[0].radius: expected a number"},
    {"wrong_type_bool.json", false, "render.shadows: expected true or false"},
    {"short_vector.json", false, "lights[0].position"},
    {"missing_camera.json", true, "camera: missing"},
    {"shapes_not_array.json", false, "shapes: expected an array"},
    {"shape_without_type.json", false, "shapes[0].type"},
    {"missing_obj.json", true, "shapes[0].file: file not found"},
    {"broken_obj_garbage.json", true, "shapes[0].file"},
    {"broken_obj_index.json", true, "shapes[0].file"},
    {"negative_radius.json", true, "shapes[0].radius: must be positive"},
    {"zero_direction.json", true, "lights[0].direction: direction has zero length"},
    {"negative_intensity.json", false, "lights[0].intensity"},
    {"unknown_material_name.json", true, "shapes[0].material: unknown material \"chrome\""},
    {"unknown_material_type.json", true, "materials.white: unknown material type \"marble\""},
    {"unknown_light_type.json", true, "lights[0]: unknown light type \"laser\""},
    {"unknown_shape_type.json", false, "shapes[0]: unknown shape type \"torus\""},
    {"albedo_above_one.json", true, "materials.white.albedo"},
    {"bad_phong_variant.json", false, "materials.white.variant"},
    {"bad_resolution.json", true, "camera.resolution"},
    {"resolution_not_integers.json", false, "camera.resolution"},
    {"fov_zero.json", true, "camera.fov_y"},
    {"fov_180.json", true, "camera.fov_y"},
    {"look_at_position.json", true, "camera.look_at"},
    {"up_parallel.json", true, "camera.up"},
    {"unknown_camera_type.json", false, "camera.type"},
    {"ortho_with_fov.json", false, "camera.fov_y: only applies to a perspective camera"},
    {"unknown_estimator.json", true, "render.estimator: unknown estimator 'magic'"},
    {"zero_spp.json", false, "render.spp"},
    {"spot_falloff.json", true, "lights[0].falloff_start"},
    {"point_falloff.json", false, "lights[0].falloff"},
    {"quad_parallel_edges.json", false, "shapes[0].edge_v"},
    {"bad_tessellation.json", false, "shapes[0].tessellation"},
    {"bad_ambient.json", false, "ambient"},
};

// Runs `args`, with -o pointing into a fresh directory, and checks the
// failure contract. `must_name` are substrings the single line must hold.
void expect_bad_input(std::vector<std::string> args, const std::vector<std::string>& must_name,
                      bool add_output = true) {
  ScratchDir dir;
  const std::string out = (dir / "out.exr").string();
  if (add_output) args.insert(args.end(), {"-o", out, "--preview", (dir / "out.png").string()});
  const RunResult r = run_radiant(args);
  std::string joined;
  for (const auto& a : args) joined += a + " ";
  SCOPED_TRACE("radiant " + joined);
  EXPECT_EQ(r.status, 2) << r.err;
  const auto lines = r.err_lines();
  ASSERT_EQ(lines.size(), 1u) << r.err;
  EXPECT_EQ(lines[0].rfind("radiant: error: ", 0), 0u) << lines[0];
  for (const std::string& s : must_name) EXPECT_NE(lines[0].find(s), std::string::npos) << lines[0] << "\nlacks: " << s;
  EXPECT_TRUE(r.out.empty()) << r.out;
  // Neither the output nor a temporary file.
  EXPECT_TRUE(dir.entries().empty()) << dir.entries().front();
}

TEST(SceneErrors, BadSceneFilesExitTwoWithOneLineNamingFileAndField) {
  // Starting the binary loads some 260 shared libraries (OpenImageIO's), so
  // at least 20 files, one of each kind the issue lists, go through it; the
  // test below checks every file's message through the same library calls.
  size_t through_binary = 0;
  for (const BadScene& c : kBadScenes) {
    if (!c.binary) continue;
    ++through_binary;
    const std::string scene = source_path("scenes/errors/" + std::string(c.file)).string();
    expect_bad_input({"render", scene}, {scene, c.field});
  }
  EXPECT_GE(through_binary, 20u);
}

TEST(SceneErrors, EveryBadSceneFileIsAnInputErrorNamingFileAndField) {
  ASSERT_GE(kBadScenes.size(), 20u);
  for (const BadScene& c : kBadScenes) {
    const std::string scene = source_path("scenes/errors/" + std::string(c.file)).string();
    SCOPED_TRACE(scene);
    try {
      // What `radiant render` does before rendering.
      SceneDescription desc = parse_scene_file(scene);
      RenderOptions options;
      apply_render_block(desc.render, options);
      build_scene(desc);
      ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.rfind(scene + ": ", 0), 0u) << what;
      EXPECT_NE(what.find(c.field), std::string::npos) << what << "\nlacks: " << c.field;
      EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    }
  }
}

TEST(SceneErrors, EveryFileUnderScenesErrorsIsCovered) {
  // A new file under scenes/errors/ must get an entry above.
  for (const auto& e : std::filesystem::directory_iterator(source_path("scenes/errors"))) {
    if (e.path().extension() != ".json") continue;
    const std::string name = e.path().filename().string();
    bool found = false;
    for (const BadScene& c : kBadScenes) found = found || name == c.file;
    EXPECT_TRUE(found) << name;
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
}

TEST(SceneErrors, TheHarnessSeesASuccessfulRender) {
  // The same checks on a valid scene must fail, or the tests above prove nothing.
  ScratchDir scenes;
  const std::string scene = scenes.write("valid.json", kValidScene).string();
  ScratchDir dir;
  const RunResult r = run_radiant({"render", scene, "-o", (dir / "out.exr").string(), "--quiet"});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"out.exr"});
}

TEST(SceneErrors, HelpPrintsUsageOnStdoutAndExitsZero) {
  const RunResult r = run_radiant({"render", "--help"});
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("usage: radiant render SCENE.json"), std::string::npos);
  EXPECT_TRUE(r.err.empty());
}

}  // namespace
}  // namespace radiant::test
