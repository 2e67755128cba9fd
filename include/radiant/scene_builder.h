// What a light or shape factory may add to the scene under construction: the
// visible surfaces of emitters and meshes, and shared geometry.
#pragma once

#include <radiant/scene.h>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace radiant {

class ParamSet;

class SceneBuilder {
 public:
  explicit SceneBuilder(Scene& scene, bool strict_energy = false) : m_scene(scene), m_strict_energy(strict_energy) {}

  // Records a warning in Scene::warnings (printed by build_scene's caller).
  void warn(const std::string& message) { m_scene.warnings.push_back(message); }
  // --strict-energy: a material that breaks the energy rule is an error, not
  // a warning (bsdfs/energy.h).
  bool strict_energy() const { return m_strict_energy; }
  // Records a file the build read whole (Scene::input_files); `path` and
  // `mtl_files` as the loader named them (made absolute and normal here).
  void record_input(const std::filesystem::path& file, std::string digest,
                    const std::vector<std::filesystem::path>& mtl_files);

  // The index the light being created will have in Scene::lights.
  int next_light_index() const { return static_cast<int>(m_scene.lights.size()); }
  // Adds a triangle surface (owned by the scene) and returns the stable mesh.
  const TriangleMesh* add_mesh(std::unique_ptr<TriangleMesh> mesh, std::vector<int> face_bsdf, int light,
                               Vec3 tangent = Vec3(0.0f));
  void add_sphere(Vec3 center, float radius, int bsdf, int light);
  // Appends a light to Scene::lights and returns its index.
  int add_light(std::unique_ptr<Light> light);
  // The two triangles of the parallelogram corner + s edge_u + t edge_v,
  // counter-clockwise about edge_u x edge_v.
  static std::unique_ptr<TriangleMesh> quad_mesh(Vec3 corner, Vec3 edge_u, Vec3 edge_v);
  // Throws InputError (naming edge_u or edge_v of `p`) unless both edges and
  // their cross product can be normalised in float: not zero, not parallel,
  // squared lengths neither denormal nor infinite.
  static void check_quad_edges(const ParamSet& p, Vec3 edge_u, Vec3 edge_v);

 private:
  Scene& m_scene;
  bool m_strict_energy = false;
};

}  // namespace radiant
