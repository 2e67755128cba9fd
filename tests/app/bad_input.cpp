#include "app/bad_input.h"

#include <radiant/error.h>
#include <radiant/memory_budget.h>
#include <radiant/render.h>
#include <radiant/scene.h>
#include <radiant/scene_file.h>
#include <radiant/scene_loader.h>

#include <gtest/gtest.h>

namespace radiant::test {

void expect_bad_input(std::vector<std::string> args, const std::vector<std::string>& must_name, bool add_output) {
  ScratchDir dir;
  if (add_output) {
    args.insert(args.end(), {"-o", (dir / "out.exr").string(), "--preview", (dir / "out.png").string(),
                             "--stats-json", (dir / "stats.json").string()});
  }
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
  // Neither the outputs nor a temporary file.
  EXPECT_TRUE(dir.entries().empty()) << dir.entries().front();
}

void expect_library_rejects(const std::string& scene, const std::vector<std::string>& must_name) {
  SCOPED_TRACE(scene);
  try {
    SceneDescription desc = parse_scene_file(scene);
    RenderOptions options;
    apply_render_block(desc.render, options);
    const Scene built = build_scene(desc);
    check_render_memory(built.camera.width(), built.camera.height(), 0, desc.file + ": camera.resolution");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind(scene + ": ", 0), 0u) << what;
    for (const std::string& s : must_name) EXPECT_NE(what.find(s), std::string::npos) << what << "\nlacks: " << s;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
}

std::string write_scene_with(const ScratchDir& dir, const std::string& name, const std::string& shape,
                             const std::string& light) {
  const std::string text = R"({
  "camera": {"position": [0, 1, 3], "look_at": [0, 1, 0], "resolution": [8, 8]},
  "materials": {"white": {"type": "lambert", "albedo": 0.8}},
  "shapes": [)" + shape + R"(],
  "lights": [)" + light + R"(],
  "render": {"spp": 2}
})";
  return dir.write(name, text).string();
}

}  // namespace radiant::test
