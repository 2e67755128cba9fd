// Bad input through the real binary (SPEC.md "Exit status"): every case exits
// with status 2, prints exactly one line on stderr naming the file and the
// field, and leaves no output file and no temporary file behind.
#include "app/binary_runner.h"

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
  const char* field;  // the JSON path the message must name
};

// One file per mistake; the first line of each says what is wrong with it.
const std::vector<BadScene> kBadScenes = {
    {"malformed_json.json", "camera.position: malformed JSON at line 3, column"},
    {"unterminated_comment.json", "malformed JSON at line 9"},
    {"not_an_object.json", "must be a JSON object"},
    {"nan.json", "shapes[0].radius: malformed JSON"},
    {"overflow.json", "lights[0].intensity: malformed JSON"},
    {"unknown_top_level_key.json", "lightz: unknown field"},
    {"unknown_light_key.json", "lights[0].radius: unknown field"},
    {"unknown_render_key.json", "render.sample_count: unknown field"},
    {"wrong_type.json", "shapes[0].radius: expected a number"},
    {"wrong_type_bool.json", "render.shadows: expected true or false"},
    {"short_vector.json", "lights[0].position"},
    {"missing_camera.json", "camera: missing"},
    {"shapes_not_array.json", "shapes: expected an array"},
    {"shape_without_type.json", "shapes[0].type"},
    {"missing_obj.json", "shapes[0].file: file not found"},
    {"broken_obj_garbage.json", "shapes[0].file"},
    {"broken_obj_index.json", "shapes[0].file"},
    {"negative_radius.json", "shapes[0].radius: must be positive"},
    {"zero_direction.json", "lights[0].direction: direction has zero length"},
    {"negative_intensity.json", "lights[0].intensity"},
    {"unknown_material_name.json", "shapes[0].material: unknown material \"chrome\""},
    {"unknown_material_type.json", "materials.white: unknown material type \"marble\""},
    {"unknown_light_type.json", "lights[0]: unknown light type \"laser\""},
    {"unknown_shape_type.json", "shapes[0]: unknown shape type \"torus\""},
    {"albedo_above_one.json", "materials.white.albedo"},
    {"bad_phong_variant.json", "materials.white.variant"},
    {"bad_resolution.json", "camera.resolution"},
    {"resolution_not_integers.json", "camera.resolution"},
    {"fov_zero.json", "camera.fov_y"},
    {"fov_180.json", "camera.fov_y"},
    {"look_at_position.json", "camera.look_at"},
    {"up_parallel.json", "camera.up"},
    {"unknown_camera_type.json", "camera.type"},
    {"unknown_estimator.json", "render.estimator: unknown estimator 'magic'"},
    {"zero_spp.json", "render.spp"},
    {"spot_falloff.json", "lights[0].falloff_start"},
    {"point_falloff.json", "lights[0].falloff"},
    {"quad_parallel_edges.json", "shapes[0].edge_v"},
    {"bad_tessellation.json", "shapes[0].tessellation"},
    {"bad_ambient.json", "ambient"},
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

TEST(SceneErrors, EveryBadSceneFileExitsTwoWithOneLineNamingFileAndField) {
  ASSERT_GE(kBadScenes.size(), 20u);
  for (const BadScene& c : kBadScenes) {
    const std::string scene = source_path("scenes/errors/" + std::string(c.file)).string();
    expect_bad_input({"render", scene}, {scene, c.field});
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
      {{"--spp", "-3"}, "--spp"},
      {{"--fast"}, "unknown option '--fast'"},
      {{"--aov", "albedo,colour"}, "--aov: unknown AOV 'colour'"},
      {{"--estimator", "magic"}, "--estimator: unknown estimator"},
      {{"--sampler", "halton9"}, "--sampler"},
      {{"--shading", "gooraud"}, "--shading"},
      {{"--light-selection", "most"}, "--light-selection"},
      {{"--resolution", "0", "10"}, "--resolution"},
      {{"--threads", "-1"}, "--threads"},
      {{"--seed", "x"}, "--seed"},
      {{"--exposure", "nan"}, "--exposure"},
      {{"--light-samples", "1.5"}, "--light-samples"},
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
  expect_bad_input({"render", scene, "-o", (dir / "out").string()}, {"-o", "extension"}, false);
  expect_bad_input({"render", scene, "-o"}, {"-o: missing value"}, false);
  expect_bad_input({"render", scene, "-o", (dir / "a.exr").string(), "--preview", (dir / "a.webpx").string()},
                   {"--preview"}, false);
  expect_bad_input({"render"}, {"missing SCENE.json"}, false);
  expect_bad_input({"render", scene, "second.json"}, {"unexpected argument 'second.json'"});
  expect_bad_input({"paint", scene}, {"unknown command 'paint'"}, false);
  expect_bad_input({}, {"missing command"}, false);
  EXPECT_TRUE(dir.entries().empty());
}

TEST(SceneErrors, MissingOrUnreadableSceneFileExitsTwo) {
  ScratchDir dir;
  const std::string missing = (dir / "nowhere.json").string();
  expect_bad_input({"render", missing}, {missing, "not found"});
  const std::string folder = (dir / "folder.json").string();
  std::filesystem::create_directory(folder);
  ScratchDir out;
  const RunResult r = run_radiant({"render", folder, "-o", (out / "x.exr").string()});
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err_lines().size(), 1u);
  EXPECT_NE(r.err.find(folder), std::string::npos);
  EXPECT_TRUE(out.entries().empty());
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
  const RunResult r = run_radiant({"--help"});
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("usage: radiant render SCENE.json"), std::string::npos);
  EXPECT_TRUE(r.err.empty());
  const RunResult r2 = run_radiant({"render", "--help"});
  EXPECT_EQ(r2.status, 0);
  EXPECT_NE(r2.out.find("usage:"), std::string::npos);
}

}  // namespace
}  // namespace radiant::test
