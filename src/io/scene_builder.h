// What a light or shape factory may add to the scene under construction: the
// visible surfaces of emitters and meshes, and shared geometry.
#pragma once

#include <radiant/scene.h>

#include <memory>
#include <string>
#include <vector>

namespace radiant {

class ParamSet;

// A warning found while a scene is built (an MTL material's Ks scaled down,
// clamped texels). Inside build_scene() it is held back and printed on
// stderr only once the scene has built, so that a scene that then fails
// prints its one error line and nothing else; outside, it is printed now.
void warn_after_build(const std::string& message);

// While one is alive, build_scene() on this thread hands its warnings to it
// instead of printing them, so that a check made after building (the memory
// budget of the resolution) can still fail with its one line. print() writes
// them to stderr; destroyed without print(), they are dropped.
class HeldWarnings {
 public:
  HeldWarnings();
  ~HeldWarnings();
  HeldWarnings(const HeldWarnings&) = delete;
  HeldWarnings& operator=(const HeldWarnings&) = delete;
  void print();

 private:
  std::vector<std::string> m_warnings;
  std::vector<std::string>* m_previous;
};

class SceneBuilder {
 public:
  explicit SceneBuilder(Scene& scene) : m_scene(scene) {}

  // The index the light being created will have in Scene::lights.
  int next_light_index() const { return static_cast<int>(m_scene.lights.size()); }
  // Adds a triangle surface (owned by the scene) and returns the stable mesh.
  const TriangleMesh* add_mesh(std::unique_ptr<TriangleMesh> mesh, std::vector<int> face_bsdf, int light,
                               Vec3 tangent = Vec3(0.0f));
  void add_sphere(Vec3 center, float radius, int bsdf, int light);
  // The two triangles of the parallelogram corner + s edge_u + t edge_v,
  // counter-clockwise about edge_u x edge_v.
  static std::unique_ptr<TriangleMesh> quad_mesh(Vec3 corner, Vec3 edge_u, Vec3 edge_v);
  // Throws InputError (naming edge_u or edge_v of `p`) unless both edges and
  // their cross product can be normalised in float: not zero, not parallel,
  // squared lengths neither denormal nor infinite.
  static void check_quad_edges(const ParamSet& p, Vec3 edge_u, Vec3 edge_v);

 private:
  Scene& m_scene;
};

}  // namespace radiant
