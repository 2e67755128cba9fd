// OBJ loading (SPEC.md "Shapes"): the file's normals where it has them,
// otherwise area-weighted vertex normals; its MTL materials where the scene
// gives no material.
#include "app/binary_runner.h"
#include "io/obj_mesh.h"
#include "support/scene_support.h"

#include <radiant/error.h>
#include <radiant/render.h>
#include <radiant/scene_file.h>
#include <radiant/scene_loader.h>

#include <gtest/gtest.h>

namespace radiant::test {
namespace {

void expect_vec_near(Vec3 a, Vec3 b, float tol) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

TEST(ObjMesh, FileNormalsAreUsedWherePresent) {
  // A flat triangle whose file normals lean away from the face normal (+z),
  // and are not unit length: they must be used, normalised.
  ScratchDir dir;
  const auto path = dir.write("tilted.obj",
                              "v 0 0 0\nv 1 0 0\nv 0 1 0\n"
                              "vn 0 0 2\nvn 1 0 1\nvn 0 1 1\n"
                              "f 1//1 2//2 3//3\n");
  const ObjData obj = load_obj(path, "test");
  EXPECT_TRUE(obj.had_normals);
  ASSERT_EQ(obj.mesh.triangle_count(), 1u);
  ASSERT_EQ(obj.mesh.normals.size(), obj.mesh.vertex_count());
  const float s = 1.0f / std::sqrt(2.0f);
  expect_vec_near(obj.mesh.normals[obj.mesh.indices[0]], Vec3(0, 0, 1), 1e-6f);
  expect_vec_near(obj.mesh.normals[obj.mesh.indices[1]], Vec3(s, 0, s), 1e-6f);
  expect_vec_near(obj.mesh.normals[obj.mesh.indices[2]], Vec3(0, s, s), 1e-6f);
}

TEST(ObjMesh, WithoutFileNormalsVertexNormalsAreAreaWeighted) {
  // Two faces share vertices 1 and 2 (the edge along x): a large one in the
  // plane z = 0 (normal +z, area 2) and a small one standing in the plane
  // y = 0 (normal +y, area 0.25). At the shared vertices the normal is the
  // area-weighted mean of the face normals.
  ScratchDir dir;
  const auto path = dir.write("fold.obj",
                              "v 0 0 0\nv 2 0 0\nv 0 2 0\nv 0 0 0.25\n"
                              "f 1 2 3\n"
                              "f 2 1 4\n");
  const ObjData obj = load_obj(path, "test");
  EXPECT_FALSE(obj.had_normals);
  ASSERT_EQ(obj.mesh.vertex_count(), 4u);
  const Vec3 n_big(0, 0, 1), n_small(0, 1, 0);
  const float a_big = 2.0f, a_small = 0.25f;
  const Vec3 weighted = glm::normalize(a_big * n_big + a_small * n_small);
  const Vec3 unweighted = glm::normalize(n_big + n_small);
  // The two candidates differ clearly, so the check below can tell them apart.
  ASSERT_GT(glm::length(weighted - unweighted), 0.3f);
  for (uint32_t v : {0u, 1u}) expect_vec_near(obj.mesh.normals[v], weighted, 1e-5f);
  expect_vec_near(obj.mesh.normals[2], n_big, 1e-6f);
  expect_vec_near(obj.mesh.normals[3], n_small, 1e-6f);
}

TEST(ObjMesh, BrokenFilesAreInputErrorsNamingTheField) {
  ScratchDir dir;
  const auto out_of_range = dir.write("bad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n");
  EXPECT_THROW(load_obj(out_of_range, "scene.json: shapes[0].file"), InputError);
  const auto empty = dir.write("empty.obj", "# nothing\n");
  try {
    load_obj(empty, "scene.json: shapes[0].file");
    FAIL() << "no error for an OBJ without faces";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("scene.json: shapes[0].file"), std::string::npos) << e.what();
  }
}

constexpr const char* kMtl =
    "newmtl clay\nKd 0.2 0.4 0.6\n"
    "newmtl chalk\nKd 0.9 0.9 0.9\n";
// Two quads facing the camera (+z), the left one of clay, the right of chalk.
constexpr const char* kObj =
    "mtllib two.mtl\n"
    "v -1 -0.5 0\nv 0 -0.5 0\nv 0 0.5 0\nv -1 0.5 0\n"
    "v 0 -0.5 0\nv 1 -0.5 0\nv 1 0.5 0\nv 0 0.5 0\n"
    "usemtl clay\nf 1 2 3\nf 1 3 4\n"
    "usemtl chalk\nf 5 6 7\nf 5 7 8\n";

// The albedo AOV at pixels (0, 0) and (1, 0) of a 2x1 orthographic view.
std::pair<Rgb, Rgb> albedo_left_right(const std::string& shape, const ScratchDir& dir) {
  const std::string json = R"({
    "camera": {"type": "orthographic", "position": [0, 0, 2], "look_at": [0, 0, 0], "height": 0.8,
               "resolution": [2, 1]},
    "materials": {"grey": {"type": "lambert", "albedo": 0.3}},
    "shapes": [)" + shape + R"(]
  })";
  const Scene scene = build_scene(parse_scene_text(json, "test.json", dir.path()));
  RenderOptions o;
  o.spp = 1;
  const Image image = render(scene, o, {"albedo"});
  const int c = image.channel("albedo.R");
  const auto at = [&](int x) { return Rgb(image.at(c, x, 0), image.at(c + 1, x, 0), image.at(c + 2, x, 0)); };
  return {at(0), at(1)};
}

TEST(ObjMesh, MtlMaterialsAreUsedWhenTheSceneGivesNone) {
  ScratchDir dir;
  dir.write("two.mtl", kMtl);
  dir.write("two.obj", kObj);
  const auto [left, right] = albedo_left_right(R"({"type": "mesh", "file": "two.obj"})", dir);
  expect_vec_near(left, Rgb(0.2f, 0.4f, 0.6f), 1e-6f);
  expect_vec_near(right, Rgb(0.9f), 1e-6f);
}

TEST(ObjMesh, ASceneMaterialOverridesTheMtl) {
  ScratchDir dir;
  dir.write("two.mtl", kMtl);
  dir.write("two.obj", kObj);
  const auto [left, right] = albedo_left_right(R"({"type": "mesh", "file": "two.obj", "material": "grey"})", dir);
  expect_vec_near(left, Rgb(0.3f), 1e-6f);
  expect_vec_near(right, Rgb(0.3f), 1e-6f);
}

TEST(ObjMesh, TheDefaultSceneMeshLoads) {
  const ObjData obj = load_obj(source_path("scenes/meshes/icosphere.obj"), "test");
  EXPECT_EQ(obj.mesh.triangle_count(), 80u);
  EXPECT_EQ(obj.mesh.vertex_count(), 42u);
  EXPECT_FALSE(obj.had_normals);
  ASSERT_EQ(obj.materials.size(), 1u);
  EXPECT_EQ(obj.materials[0].name, "gold");
}

}  // namespace
}  // namespace radiant::test
