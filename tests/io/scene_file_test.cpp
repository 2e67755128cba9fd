// The scene parser without rendering: syntax errors with line:column and
// JSON path, comments, unknown keys, the render block and sphere
// tessellation.
#include "support/scene_support.h"

#include <radiant/error.h>
#include <radiant/scene_file.h>

#include <gtest/gtest.h>

namespace radiant::test {
namespace {

std::string error_of(const std::string& text) {
  try {
    parse_scene_text(text, "s.json", ".");
  } catch (const InputError& e) {
    return e.what();
  }
  return "<no error>";
}

TEST(SceneFile, SyntaxErrorsNameLineColumnAndPath) {
  const std::string text =
      "{\n"
      "  \"camera\": {\"resolution\": [8, 8]},\n"
      "  \"lights\": [{}, {\"type\": \"point\", \"intensity\": 1.5.2}]\n"
      "}\n";
  const std::string e = error_of(text);
  EXPECT_EQ(e.rfind("s.json: lights[1].intensity: malformed JSON at line 3, column ", 0), 0u) << e;
  // The column (1-based) is that of the second decimal point.
  EXPECT_NE(e.find("line 3, column 52"), std::string::npos) << e;
}

TEST(SceneFile, ErrorsNameTheLineAndColumnOfTheirEntity) {
  // Comments, strings holding braces, brackets, commas, colons and escaped
  // quotes, and a byte order mark must not throw the positions off.
  const std::string text =
      "\xEF\xBB\xBF{ /* {\"x\": [1, 2]} */\n"                          // 1
      "  \"camera\": {\"resolution\": [8, 8], // \"fov_y\": [\n"        // 2
      "    \"fov_y\": 30},\n"                                          // 3
      "  \"materials\": {\"a \\\"{[,:\": {\"type\": \"lambert\",\n"     // 4
      "                                \"kd\": -1}},\n"               // 5
      "  \"lights\": [ {\"type\": \"point\"},\n"                       // 6
      "     {\"type\": \"spot\", \"cone_angle\": \"wide\"}],\n"          // 7
      "  \"ambient\": \"sometimes\"\n"                                 // 8
      "}\n";
  const SceneDescription d = parse_scene_text(text, "s.json", ".");
  const auto message = [](const auto& f) {
    try {
      f();
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("<no error>");
  };
  EXPECT_EQ(message([&] { d.camera.get_float("fov_y"); d.camera.get_bool("fov_y", false); }),
            "s.json:3:5: camera.fov_y: expected true or false, got number");
  EXPECT_EQ(message([&] { d.camera.get_vec3("position"); }), "s.json:2:3: camera.position: missing required field");
  ASSERT_EQ(d.materials.size(), 1u);
  EXPECT_EQ(d.materials[0].name, "a \"{[,:");
  EXPECT_EQ(message([&] { d.materials[0].params.get_rgb("kd"); }),
            "s.json:5:33: materials.a \"{[,:.kd: colour components must not be negative");
  ASSERT_EQ(d.lights.size(), 2u);
  EXPECT_EQ(message([&] { d.lights[0].params.fail("", "no"); }), "s.json:6:15: lights[0]: no");
  EXPECT_EQ(message([&] { d.lights[1].params.get_float("cone_angle"); }),
            "s.json:7:23: lights[1].cone_angle: expected a number, got string");
  EXPECT_EQ(message([&] { build_scene(d); }).rfind("s.json:", 0), 0u);
  // Errors found while reading the sections, and a duplicate key.
  EXPECT_EQ(error_of("{\"camera\": {},\n \"lights\": [1]}"), "s.json:2:13: lights[0]: expected an object");
  EXPECT_EQ(error_of("{\"camera\": {},\n \"shapes\": [{}]}"), "s.json:2:13: shapes[0].type: missing or not a string");
  EXPECT_EQ(error_of("{\"camera\": {},\n\n \"camera\": {}}"), "s.json:3:2: camera: duplicate key");
  EXPECT_EQ(error_of("\n [1]"), "s.json:2:2: the scene must be a JSON object");
  EXPECT_EQ(error_of("{\"render\": {}}"), "s.json:1:1: camera: missing required field");
}

TEST(SceneFile, CommentsAreAllowed) {
  const SceneDescription d = parse_scene_text(
      "// a comment\n{ /* block */ \"camera\": {\"fov_y\": 30} // trailing\n}\n", "s.json", ".");
  EXPECT_EQ(d.camera.get_float("fov_y"), 30.0f);
}

TEST(SceneFile, UnknownKeysAreErrors) {
  EXPECT_EQ(error_of(R"({"camera": {}, "shape": []})"), "s.json:1:16: shape: unknown field");
  const SceneDescription d = parse_scene_text(R"({"camera": {"fov_y": 30, "fovy": 2}})", "s.json", ".");
  d.camera.get_float("fov_y");
  try {
    d.camera.check_unused();
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "s.json:1:26: camera.fovy: unknown field");
  }
}

TEST(SceneFile, NumbersBeyondFloatAreRejected) {
  const SceneDescription d = parse_scene_text(R"({"camera": {"fov_y": 1e300}})", "s.json", ".");
  EXPECT_THROW(d.camera.get_float("fov_y"), InputError);
  EXPECT_NE(error_of(R"({"camera": {"fov_y": 1e999}})").find("camera.fov_y"), std::string::npos);
}

TEST(SceneFile, IntegersBeyondIntAreRejectedNotWrapped) {
  // 2^32 + 2 would wrap to 2, a valid n_theta.
  const SceneDescription d = parse_scene_text(
      R"({"camera": {"a": [4294967298, 8], "b": 18446744073709551615, "c": [3, 4]}})", "s.json", ".");
  EXPECT_THROW(d.camera.get_int_list("a"), InputError);
  EXPECT_THROW(d.camera.get_int("b", 0), InputError);
  EXPECT_EQ(d.camera.get_int_list("c"), (std::vector<int>{3, 4}));
}

TEST(SceneFile, RenderBlockSetsEveryOption) {
  const SceneDescription d = parse_scene_text(R"({"camera": {}, "render": {
      "spp": 7, "estimator": "bsdf", "sampler": "stratified", "seed": 42, "shadows": false,
      "shading": "gouraud", "light_selection": "power", "light_samples": 3, "bsdf_samples": 2,
      "exposure": -1.5}})",
                                              "s.json", ".");
  RenderOptions o;
  apply_render_block(d.render, o);
  EXPECT_EQ(o.spp, 7);
  EXPECT_EQ(o.estimator, Estimator::Bsdf);
  EXPECT_EQ(o.sampler, SamplerType::Stratified);
  EXPECT_EQ(o.seed, 42u);
  EXPECT_FALSE(o.shadows);
  EXPECT_EQ(o.shading, ShadingMode::Gouraud);
  EXPECT_EQ(o.light_selection, LightSelection::Power);
  EXPECT_EQ(o.light_samples, 3);
  EXPECT_EQ(o.bsdf_samples, 2);
  EXPECT_EQ(o.exposure, -1.5f);
}

TEST(SceneFile, TessellatedSphereIsATriangleMesh) {
  const std::string shape = R"({"camera": {}, "materials": {"m": {"type": "lambert", "albedo": 0.5}},
      "shapes": [{"type": "sphere", "center": [1, 2, 3], "radius": 0.5, "material": "m" TESS}]})";
  const auto with = [&](const std::string& tess) {
    std::string s = shape;
    s.replace(s.find("TESS"), 4, tess);
    return scene_from_json(s);
  };
  const Scene exact = with("");
  ASSERT_EQ(exact.surfaces.size(), 1u);
  EXPECT_EQ(exact.surfaces[0].kind, Surface::Kind::Sphere);

  const Scene mesh = with(R"(, "tessellation": [8, 16])");
  ASSERT_EQ(mesh.surfaces.size(), 1u);
  ASSERT_EQ(mesh.surfaces[0].kind, Surface::Kind::Triangles);
  const TriangleMesh& m = *mesh.surfaces[0].mesh;
  // 8 rings of 16 quads, the two polar rings as single triangles.
  EXPECT_EQ(m.triangle_count(), size_t(2 * 8 * 16 - 2 * 16));
  for (size_t v = 0; v < m.vertex_count(); ++v) {
    EXPECT_NEAR(glm::length(m.positions[v] - Vec3(1, 2, 3)), 0.5f, 1e-6f);
    // Exact radial normals at the vertices.
    EXPECT_NEAR(glm::dot(m.normals[v], glm::normalize(m.positions[v] - Vec3(1, 2, 3))), 1.0f, 1e-5f);
  }
  // Counter-clockwise seen from outside.
  for (size_t t = 0; t < m.triangle_count(); ++t) {
    const Vec3 c = (m.vertex(t, 0) + m.vertex(t, 1) + m.vertex(t, 2)) / 3.0f;
    EXPECT_GT(glm::dot(m.face_normal(t), c - Vec3(1, 2, 3)), 0.0f) << t;
  }
}

}  // namespace
}  // namespace radiant::test
