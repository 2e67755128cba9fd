#include "lights/mesh.h"

#include <radiant/error.h>
#include <radiant/scene.h>
#include <radiant/scene_file.h>
#include <radiant/scene_loader.h>
#include <radiant/spherical.h>

#include "lights/light_test_support.h"
#include "support/scene_support.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace radiant {
namespace {

// Three triangles of different areas in the plane y = h, counter-clockwise
// seen from below (normal -y), side by side so none hides another.
TriangleMesh fan(float h, float scale = 1.0f) {
  TriangleMesh m;
  m.positions = {Vec3(-1, h, -1), Vec3(1, h, -1), Vec3(0, h, 0.5f), Vec3(1.5f, h, 1.5f), Vec3(-1.5f, h, 1.0f)};
  for (size_t i = 0; i < m.positions.size(); ++i) m.positions[i] = Vec3(scale, 1.0f, scale) * m.positions[i];
  m.indices = {0, 1, 2, 1, 3, 2, 0, 2, 4};
  m.finish();
  return m;
}

std::vector<Vec3> triangles_of(const TriangleMesh& m) {
  std::vector<Vec3> t;
  for (size_t i = 0; i < m.triangle_count(); ++i)
    for (int k = 0; k < 3; ++k) t.push_back(m.vertex(i, k));
  return t;
}

struct Case {
  const char* name;
  TriangleMesh mesh;
  std::vector<Rgb> radiance;
  ShadingPoint sp;
};

const ShadingPoint kUp{Vec3(0.0f), Vec3(0, 1, 0), Vec3(0, 1, 0)};

std::vector<Case> cases() {
  std::vector<Case> c;
  c.push_back({"near", fan(0.7f), {Rgb(1.0f)}, kUp});
  c.push_back({"far", fan(30.0f), {Rgb(1.0f)}, kUp});
  // Per-face radiance: triangles chosen by power.
  c.push_back({"power", fan(1.0f), {Rgb(1.0f), Rgb(5.0f, 0, 0), Rgb(0.2f)}, kUp});
  // The fan off to the side, straddling the receiver's horizon.
  c.push_back({"grazing", fan(0.1f), {Rgb(1.0f)}, {Vec3(3.0f, 0.0f, 0.0f), Vec3(0, 1, 0), Vec3(0, 1, 0)}});
  // The fan just above the receiver: the triangle over it subtends nearly a
  // hemisphere and is area sampled.
  c.push_back({"hemisphere", fan(0.003f), {Rgb(1.0f)}, kUp});
  // A tiny fan far away: solid angles below the warp's range, area sampled.
  c.push_back({"tiny", fan(10.0f, 1e-3f), {Rgb(1.0f)}, kUp});
  return c;
}

test::HitFunction hit_of(const TriangleMesh& m) {
  const auto tris = triangles_of(m);
  return [tris](Vec3 o, Vec3 d) { return test::hit_triangles(tris, o, d); };
}

double front_solid_angle(const TriangleMesh& m, Vec3 p) {
  double sum = 0.0;
  for (size_t i = 0; i < m.triangle_count(); ++i) {
    if (glm::dot(p - m.vertex(i, 0), m.face_normal(i)) > 0.0f)
      sum += triangle_solid_angle(p, m.vertex(i, 0), m.vertex(i, 1), m.vertex(i, 2));
  }
  return sum;
}

TEST(MeshLight, Chi2EveryStrategyAndReceiver) {
  test::Chi2Options options;
  options.tests = 2 * int(cases().size());
  options.sub = 16;
  for (const Case& c : cases()) {
    const MeshLight light(&c.mesh, c.radiance);
    const auto map = test::triangles_map(triangles_of(c.mesh), c.sp.p);
    for (LightStrategy strategy : {LightStrategy::Best, LightStrategy::Area}) {
      const auto r = test::light_chi2(light, c.sp, strategy, hit_of(c.mesh), map, options);
      EXPECT_TRUE(r.passed) << c.name << " strategy " << int(strategy) << "\n" << r.report;
    }
  }
}

TEST(MeshLight, Chi2RejectsAPdfThatIgnoresTheHitTriangle) {
  // pdf_li queried with the wrong triangle (always 0) must fail when the
  // triangles have different probabilities.
  const Case c = cases()[2];
  const MeshLight light(&c.mesh, c.radiance);
  struct WrongPrim final : Light {
    const MeshLight& l;
    explicit WrongPrim(const MeshLight& m) : l(m) {}
    std::optional<LightSample> sample_li(const ShadingPoint& sp, Vec2 u, LightStrategy s) const override {
      return l.sample_li(sp, u, s);
    }
    float pdf_li(const ShadingPoint& sp, Vec3 wi, const LightHit& h, LightStrategy s) const override {
      LightHit h0 = h;
      h0.prim = 0;
      return l.pdf_li(sp, wi, h0, s);
    }
    bool is_delta() const override { return false; }
    float power() const override { return 1.0f; }
    std::string name() const override { return "wrong"; }
  } wrong(light);
  const auto map = test::triangles_map(triangles_of(c.mesh), c.sp.p);
  test::Chi2Options options;
  options.sub = 16;
  EXPECT_FALSE(test::light_chi2(wrong, c.sp, LightStrategy::Best, hit_of(c.mesh), map, options).passed);
}

TEST(MeshLight, SamplePdfMatchesPdfLi) {
  for (const Case& c : cases()) {
    SCOPED_TRACE(c.name);
    const MeshLight light(&c.mesh, c.radiance);
    for (LightStrategy strategy : {LightStrategy::Best, LightStrategy::Area}) {
      const int ok = test::check_sample_pdf_consistency(light, c.sp, strategy, hit_of(c.mesh), 2000);
      EXPECT_GT(ok, 1000);  // the receivers see the front of most of the light
    }
  }
}

TEST(MeshLight, InversePdfIsTheSolidAngle) {
  for (const Case& c : cases()) {
    const MeshLight light(&c.mesh, c.radiance);
    const double omega = front_solid_angle(c.mesh, c.sp.p);
    EXPECT_GT(omega, 0.0) << c.name;
    for (LightStrategy strategy : {LightStrategy::Best, LightStrategy::Area}) {
      const auto e = test::inverse_pdf_estimate(light, c.sp, strategy, 100000);
      if (e.stderr_ < 1e-6 * e.mean) {
        EXPECT_NEAR(e.mean, omega, 1e-5 * omega) << c.name;  // no variance to speak of
      } else {
        const auto t = test::t_test(e, omega);
        EXPECT_TRUE(t.passed) << c.name << " strategy " << int(strategy) << ": " << t.report;
      }
    }
  }
}

TEST(MeshLight, TheCasesExerciseEveryTechnique) {
  // "hemisphere" has a triangle above kMaxSphericalTriangleSolidAngle and
  // "tiny" triangles below kMinSphericalSolidAngle: both area sampled.
  const auto omega = [](const Case& c, size_t i) {
    return triangle_solid_angle(c.sp.p, c.mesh.vertex(i, 0), c.mesh.vertex(i, 1), c.mesh.vertex(i, 2));
  };
  const auto all = cases();
  EXPECT_GT(omega(all[4], 0), kMaxSphericalTriangleSolidAngle);
  for (size_t i = 0; i < 3; ++i) EXPECT_LT(omega(all[5], i), kMinSphericalSolidAngle);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_GT(omega(all[0], i), kMinSphericalSolidAngle);
    EXPECT_LT(omega(all[0], i), kMaxSphericalTriangleSolidAngle);
  }
}

TEST(MeshLight, SelectionByPowerAndPerFaceRadiance) {
  const Case c = cases()[2];
  const MeshLight light(&c.mesh, c.radiance);
  double total = 0.0;
  for (size_t i = 0; i < 3; ++i) total += c.mesh.area(i) * luminance(c.radiance[i]);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_NEAR(light.triangle_probability(i), c.mesh.area(i) * luminance(c.radiance[i]) / total, 1e-6);
    EXPECT_EQ(light.triangle_radiance(i), c.radiance[i]);
  }
  EXPECT_NEAR(light.power(), M_PI * total, 1e-4 * total);
}

TEST(MeshLight, EmitsOnTheCounterClockwiseSideOnly) {
  const TriangleMesh m = fan(1.0f);
  const MeshLight light(&m, {Rgb(2.0f)});
  const auto below = test::hit_triangles(triangles_of(m), Vec3(0.0f), Vec3(0, 1, 0));
  ASSERT_TRUE(below);
  EXPECT_EQ(light.le(Vec3(0, 1, 0), *below), Rgb(2.0f));
  const ShadingPoint above{Vec3(0, 2, 0), Vec3(0, -1, 0), Vec3(0, -1, 0)};
  const auto from_above = test::hit_triangles(triangles_of(m), above.p, Vec3(0, -1, 0));
  ASSERT_TRUE(from_above);
  EXPECT_EQ(light.le(Vec3(0, -1, 0), *from_above), Rgb(0.0f));
  for (LightStrategy strategy : {LightStrategy::Best, LightStrategy::Area}) {
    for (int i = 0; i < 8; ++i) EXPECT_FALSE(light.sample_li(above, Vec2(i / 8.0f, 0.5f), strategy));
    EXPECT_EQ(light.pdf_li(above, Vec3(0, -1, 0), *from_above, strategy), 0.0f);
  }
}

// Writes an OBJ (and MTL) into a fresh temporary folder.
std::filesystem::path write_files(const std::string& name, const std::string& obj, const std::string& mtl) {
  const auto dir = std::filesystem::temp_directory_path() / ("radiant_mesh_test_" + name);
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "m.obj") << obj;
  if (!mtl.empty()) std::ofstream(dir / "m.mtl") << mtl;
  return dir;
}

// Two unit squares in the plane z = 0 facing +z: x in [-1, 0] and [0, 1].
const char* kTwoSquares = R"(mtllib m.mtl
v -1 -1 0
v 0 -1 0
v 0 1 0
v -1 1 0
v 1 -1 0
v 1 1 0
usemtl lamp
f 1 2 3
f 1 3 4
usemtl grey
f 2 5 6
f 2 6 3
)";

TEST(MeshLight, ObjFacesWithKeBecomeAMeshLight) {
  const auto dir = write_files("ke", kTwoSquares, "newmtl lamp\nKd 0 0 0\nKe 3 2 1\nnewmtl grey\nKd 0.5 0.5 0.5\n");
  const auto scene_at = [&](float x) {
    const std::string json = R"({"camera": {"position": [)" + std::to_string(x) +
                             R"(, 0, 3], "look_at": [)" + std::to_string(x) +
                             R"(, 0, 0], "fov_y": 2, "resolution": [1, 1]},
      "shapes": [{"type": "mesh", "file": "m.obj"}]})";
    return build_scene(parse_scene_text(json, "test.json", dir));
  };
  const Scene scene = scene_at(-0.5f);
  ASSERT_EQ(scene.lights.size(), 1u);
  const auto* light = dynamic_cast<const MeshLight*>(scene.lights[0].get());
  ASSERT_NE(light, nullptr);
  EXPECT_EQ(light->mesh().triangle_count(), 2u);
  EXPECT_EQ(light->triangle_radiance(1), Rgb(3, 2, 1));
  int emitters = 0, reflectors = 0;
  for (const Surface& s : scene.surfaces) (s.light >= 0 ? emitters : reflectors) += 1;
  EXPECT_EQ(emitters, 1);
  EXPECT_EQ(reflectors, 1);
  RenderOptions options;
  options.spp = 4;
  options.quiet = true;
  options.threads = 1;
  EXPECT_NEAR(test::render_pixel(scene, options, 0, 0, 0).mean, 3.0, 1e-5);
  EXPECT_NEAR(test::render_pixel(scene, options, 0, 0, 2).mean, 1.0, 1e-5);
  // The grey half reflects the lamp beside it: finite, non-negative.
  const auto grey = test::render_pixel(scene_at(0.5f), options);
  EXPECT_TRUE(std::isfinite(grey.mean));
  EXPECT_GE(grey.mean, 0.0);
}

TEST(MeshLight, FromFileAndBadInput) {
  const auto dir = write_files("light", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "");
  const Scene scene = build_scene(parse_scene_text(
      R"({"camera": {}, "lights": [{"type": "mesh", "file": "m.obj", "radiance": [4, 4, 4]}]})", "test.json", dir));
  ASSERT_EQ(scene.lights.size(), 1u);
  const auto* light = dynamic_cast<const MeshLight*>(scene.lights[0].get());
  ASSERT_NE(light, nullptr);
  EXPECT_EQ(light->triangle_radiance(0), Rgb(4.0f));
  EXPECT_NEAR(light->power(), M_PI * 0.5 * 4.0, 1e-4);
  try {
    build_scene(parse_scene_text(R"({"camera": {}, "lights": [{"type": "mesh", "file": "missing.obj"}]})",
                                 "test.json", dir));
    ADD_FAILURE() << "no error for a missing file";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("lights[0].file"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace radiant
