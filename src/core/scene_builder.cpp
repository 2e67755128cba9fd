// SceneBuilder: what a plugin's factory may add to the scene under
// construction (radiant/scene_builder.h).
#include <radiant/scene_builder.h>

#include <radiant/params.h>

#include <cmath>
#include <limits>

namespace radiant {

void SceneBuilder::record_input(const std::filesystem::path& file, std::string digest,
                                const std::vector<std::filesystem::path>& mtl_files) {
  const auto normal = [](const std::filesystem::path& p) { return std::filesystem::absolute(p).lexically_normal().string(); };
  InputFileRecord record{normal(file), std::move(digest), {}};
  for (const auto& mtl : mtl_files) record.mtl_files.push_back(normal(mtl));
  m_scene.input_files.push_back(std::move(record));
}

const TriangleMesh* SceneBuilder::add_mesh(std::unique_ptr<TriangleMesh> mesh, std::vector<int> face_bsdf, int light,
                                           Vec3 tangent) {
  Surface s;
  s.kind = Surface::Kind::Triangles;
  s.mesh = mesh.get();
  s.face_bsdf = std::move(face_bsdf);
  s.light = light;
  s.tangent = tangent;
  m_scene.meshes.push_back(std::move(mesh));
  m_scene.surfaces.push_back(std::move(s));
  return m_scene.meshes.back().get();
}

void SceneBuilder::add_sphere(Vec3 center, float radius, int bsdf, int light) {
  Surface s;
  s.kind = Surface::Kind::Sphere;
  s.center = center;
  s.radius = radius;
  if (bsdf >= 0) s.face_bsdf = {bsdf};
  s.light = light;
  m_scene.surfaces.push_back(std::move(s));
}

void SceneBuilder::check_quad_edges(const ParamSet& p, Vec3 eu, Vec3 ev) {
  // Squared lengths below FLT_MIN are denormal or 0: normalising gives NaN.
  const auto representable = [](Vec3 v) {
    const float len2 = glm::dot(v, v);
    return len2 >= std::numeric_limits<float>::min() && std::isfinite(len2);
  };
  const auto length_of = [](Vec3 v) {
    std::ostringstream os;
    os << glm::length(Vec3d(v));
    return os.str();
  };
  for (const auto& [key, e] : {std::pair<const char*, Vec3>{"edge_u", eu}, {"edge_v", ev}}) {
    if (e == Vec3(0.0f)) p.fail(key, "the quad's edge has zero length");
    if (!representable(e)) p.fail(key, "the quad's edge length " + length_of(e) + " is out of float range");
  }
  const Vec3 n = glm::cross(eu, ev);
  if (n == Vec3(0.0f)) p.fail("edge_v", "the quad's edges are zero or parallel");
  if (!representable(n)) {
    p.fail("edge_v", "the quad's area " + length_of(glm::cross(Vec3d(eu), Vec3d(ev))) + " is out of float range");
  }
}

std::unique_ptr<TriangleMesh> SceneBuilder::quad_mesh(Vec3 corner, Vec3 edge_u, Vec3 edge_v) {
  auto m = std::make_unique<TriangleMesh>();
  m->positions = {corner, corner + edge_u, corner + edge_u + edge_v, corner + edge_v};
  const Vec3 n = glm::normalize(glm::cross(edge_u, edge_v));
  m->normals.assign(4, n);
  m->uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  m->indices = {0, 1, 2, 0, 2, 3};
  m->finish();
  return m;
}

int SceneBuilder::add_light(std::unique_ptr<Light> light) {
  m_scene.lights.push_back(std::move(light));
  return static_cast<int>(m_scene.lights.size()) - 1;
}

}  // namespace radiant
