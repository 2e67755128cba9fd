// The one owner of the Embree device and scene. Only src/accel/embree_scene.cpp
// includes Embree; everything else traces through this class. Geometry
// buffers are shared, not copied: they must outlive the EmbreeScene.
#pragma once

#include <radiant/math.h>

#include <memory>
#include <span>

namespace radiant {

// What a ray query returns: geometry and primitive ids in the order the
// geometry was added, the hit distance and Embree's barycentric (u, v) (for a
// triangle (v0, v1, v2): p = (1-u-v) v0 + u v1 + v v2). ng is the
// unnormalised geometric normal Embree reports.
// How many queries an EmbreeScene has answered since it was built: closest
// hits (camera and BSDF rays) and any-hit queries (shadow rays).
struct RayCounts {
  uint64_t closest = 0;
  uint64_t occluded = 0;
  uint64_t total() const { return closest + occluded; }
};

struct RayHit {
  float t = kInfinity;
  unsigned geom_id = kNoHit;
  unsigned prim_id = kNoHit;
  Vec2 uv{0.0f};
  Vec3 ng{0.0f};
  bool hit() const { return geom_id != kNoHit; }
  static constexpr unsigned kNoHit = ~0u;
};

class EmbreeScene {
 public:
  EmbreeScene();
  ~EmbreeScene();
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;

  // Adds a triangle mesh (positions: x,y,z per vertex; indices: 3 per
  // triangle) and returns its geometry id. The arrays are shared.
  unsigned add_triangles(std::span<const Vec3> positions, std::span<const uint32_t> indices, unsigned mask);
  // Adds one true sphere (Embree's round point primitive).
  unsigned add_sphere(Vec3 center, float radius, unsigned mask);
  // Builds the acceleration structure. Throws RenderError with Embree's
  // message if the device reported an error at any point.
  void commit();
  // Seconds the last commit() spent building the BVH.
  double build_seconds() const;

  // Queries answered so far, summed over the threads that asked. Counted in
  // per-thread slots, so counting costs no shared write per ray.
  RayCounts ray_counts() const;

  // Closest hits for a batch of rays (a tile of camera rays).
  void intersect(std::span<const Ray> rays, std::span<RayHit> hits) const;
  RayHit intersect(const Ray& ray) const;
  // True when anything lies on the ray within (tnear, tfar).
  bool occluded(const Ray& ray) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> m_impl;
};

}  // namespace radiant
