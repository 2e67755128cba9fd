// libFuzzer harness for the scene reader: parse_scene_file(), the "render"
// block (apply_render_block, include/radiant/integrator.h) and build_scene()
// (include/radiant/scene_file.h), in the order `radiant render` runs them.
//
// The input is a scene JSON file. It is written as scene.json into the
// process's scratch directory, next to three files a scene may name:
// mesh.obj (a tetrahedron; "mtllib mesh.mtl"), mesh.mtl (one plain and one
// emissive material, so a mesh light is built) and env.exr (an 8x4 RGB
// environment map). InputError and nlohmann::json's exceptions are the
// expected answer to bad input; a crash, a sanitizer report, a leak or any
// other exception is a finding.
//
// Bounds kept by the harness, not by radiant (docs/fuzzing.md):
// - inputs above 64 KiB are skipped;
// - a "file" naming anything outside the scratch directory (an absolute path
//   or one with "..") is skipped, so the fuzzer never reads the machine's
//   files (a large one would only be slow, a FIFO would block);
// - a sphere "tessellation" above 64 x 64 (n_theta * n_phi) is skipped: radiant accepts up
//   to 4096 x 4096 (16.8 million vertices, over a gigabyte and seconds to
//   build), which is legitimate work, not a bug, but too slow per execution.
#include "fuzz_support.h"

#include <radiant/film.h>
#include <radiant/image_io.h>
#include <radiant/integrator.h>
#include <radiant/scene.h>
#include <radiant/scene_file.h>
#include <radiant/scene_loader.h>

#include <cstddef>
#include <cstdint>

namespace {

using radiant::ParamSet;

constexpr char kMeshObj[] =
    "mtllib mesh.mtl\n"
    "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n"
    "vn 0 0 -1\nvn 0 -1 0\nvn -1 0 0\nvn 0.577 0.577 0.577\n"
    "vt 0 0\nvt 1 0\nvt 0 1\n"
    "usemtl grey\n"
    "f 1/1/1 3/3/1 2/2/1\nf 1/1/2 2/2/2 4/3/2\nf 1/1/3 4/3/3 3/2/3\n"
    "usemtl lamp\n"
    "f 2/1/4 3/2/4 4/3/4\n";
constexpr char kMeshMtl[] =
    "newmtl grey\nKd 0.5 0.5 0.5\nKs 0.2 0.2 0.2\nNs 20\n"
    "newmtl lamp\nKd 0 0 0\nKe 4 4 4\n";

void write_resources(const std::filesystem::path& dir) {
  radiant::fuzz::write_file(dir / "mesh.obj", kMeshObj);
  radiant::fuzz::write_file(dir / "mesh.mtl", kMeshMtl);
  radiant::Image env(8, 4, {"R", "G", "B"});
  for (int y = 0; y < env.height; ++y) {
    for (int x = 0; x < env.width; ++x) {
      env.at(0, x, y) = 0.25f * float(y + 1);
      env.at(1, x, y) = 0.125f * float(x + 1);
      env.at(2, x, y) = x == 3 && y == 1 ? 50.0f : 0.5f;
    }
  }
  radiant::write_image(env, (dir / "env.exr").string());
}

// True when the harness's bounds (above) accept the entity. Works on a copy,
// so the "used" marks of the original stay as build_scene expects them.
bool within_bounds(const radiant::EntityDesc& e) {
  ParamSet p = e.params;
  if (p.has("file")) {
    try {
      const std::string name = p.get_string("file");
      if (!name.empty() && name[0] == '/') return false;
      if (name.find("..") != std::string::npos) return false;
    } catch (const radiant::InputError&) {
      // Not a string: build_scene reports it.
    }
  }
  if (p.has("tessellation")) {
    try {
      const std::vector<int> t = p.get_int_list("tessellation");
      if (t.size() == 2 && int64_t(t[0]) * int64_t(t[1]) > 64 * 64) return false;
    } catch (const radiant::InputError&) {
    }
  }
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace radiant;
  if (size > fuzz::kMaxInputBytes) return -1;  // not added to the corpus
  const std::filesystem::path& dir = fuzz::scratch_dir();
  static const bool resources_written = (write_resources(dir), true);
  (void)resources_written;
  const std::filesystem::path scene = dir / "scene.json";
  fuzz::write_file(scene, std::string_view(reinterpret_cast<const char*>(data), size));
  fuzz::expect_input_errors_only([&] {
    const SceneDescription desc = parse_scene_file(scene.string());
    RenderOptions options;
    apply_render_block(desc.render, options);
    for (const auto* list : {&desc.shapes, &desc.lights}) {
      for (const EntityDesc& e : *list) {
        if (!within_bounds(e)) return;
      }
    }
    const Scene built = build_scene(desc);
    (void)built;
  });
  return 0;
}
