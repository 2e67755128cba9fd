// The renderable scene: camera, materials, lights and the surfaces Embree
// traces. Built from a SceneDescription (scene_file.h) by build_scene
// (scene_loader.h); read-only while rendering.
#pragma once

#include <radiant/bsdf.h>
#include <radiant/camera.h>
#include <radiant/embree_scene.h>
#include <radiant/light.h>
#include <radiant/math.h>

#include <cstddef>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace radiant {

// An indexed triangle mesh in world space. normals (per vertex) and uvs are
// either empty or as long as positions. `positions` carries one padding
// element at the end (Embree may read past the last vertex); vertex_count()
// excludes it.
struct TriangleMesh {
  std::vector<Vec3> positions;
  std::vector<Vec3> normals;
  std::vector<Vec2> uvs;
  std::vector<uint32_t> indices;  // 3 per triangle, counter-clockwise = front

  size_t vertex_count() const { return positions.empty() ? 0 : positions.size() - 1; }
  size_t triangle_count() const { return indices.size() / 3; }
  Vec3 vertex(size_t tri, int corner) const { return positions[indices[3 * tri + corner]]; }
  Vec3 face_normal(size_t tri) const;  // normalised, counter-clockwise
  float area(size_t tri) const;
  // Fills `normals` with area-weighted vertex normals.
  void compute_vertex_normals();
  // Appends the padding element; call once after filling positions.
  void finish();
};

// One Embree geometry: a triangle mesh or a true sphere, with its material
// (per triangle for OBJ files with several materials) and, when it is an
// emitter's visible surface, the index of its light.
struct Surface {
  enum class Kind { Triangles, Sphere };
  Kind kind = Kind::Triangles;
  const TriangleMesh* mesh = nullptr;  // Kind::Triangles
  Vec3 center{0.0f};                   // Kind::Sphere
  float radius = 0.0f;
  Vec3 tangent{0.0f};                  // optional tangent hint (quads)
  std::vector<int> face_bsdf;          // per triangle, or one entry for all
  int light = -1;                      // index into Scene::lights, or -1

  int bsdf_of(unsigned prim) const { return face_bsdf.empty() ? -1 : face_bsdf[face_bsdf.size() == 1 ? 0 : prim]; }
};

// A primary or secondary hit. ng and ns face the side the ray came from
// (SPEC.md: surfaces reflect on both sides); ng_light is the unflipped
// geometric normal, which decides which side an emitter lights.
struct SurfaceHit {
  Vec3 p{0.0f};
  Vec3 ng{0.0f};
  Vec3 ns{0.0f};
  Vec3 ng_light{0.0f};
  Vec3 dpdu{0.0f};     // tangent hint: along u of the surface
  Vec2 bary{0.0f};     // Embree's (u, v) for triangles
  float t = 0.0f;
  unsigned surface = 0;
  unsigned prim = 0;
  const Bsdf* bsdf = nullptr;  // null for a light's surface (it only emits)
  int light = -1;

  ShadingPoint shading_point() const { return {p, ns, ng}; }
  LightHit light_hit() const { return {p, ng_light, t, static_cast<int>(prim)}; }
};

// The receivers hits[index[k]], read in place by Light::sample_li_batch.
inline ReceiverPoints receiver_points(std::span<const SurfaceHit> hits, std::span<const uint32_t> index) {
  static_assert(offsetof(SurfaceHit, p) == 0);
  return {reinterpret_cast<const std::byte*>(hits.data()), sizeof(SurfaceHit), offsetof(SurfaceHit, ns),
          offsetof(SurfaceHit, ng), index};
}

enum class AmbientMode { None, Constant, Auto };
struct Ambient {
  AmbientMode mode = AmbientMode::None;
  Rgb value{0.0f};  // c_a for Constant; Auto is resolved by the classic integrator
};

// A file the scene's build read whole (an OBJ mesh): its absolute, lexically
// normal path, the digest of the bytes it read (file_digest's) and the MTL
// files it named (same form). The resume digest and the list of the files a
// scene reads (io/scene_inputs.h) take them from here instead of reading
// the file again.
struct InputFileRecord {
  std::string path, digest;
  std::vector<std::string> mtl_files;
};

class Scene {
 public:
  Scene();
  ~Scene();
  Scene(Scene&&) noexcept;
  Scene& operator=(Scene&&) noexcept;

  Camera camera;
  std::vector<std::unique_ptr<Bsdf>> bsdfs;
  std::vector<std::string> bsdf_names;
  std::vector<std::unique_ptr<Light>> lights;
  std::vector<std::unique_ptr<TriangleMesh>> meshes;
  std::vector<Surface> surfaces;  // index = Embree geometry id
  Ambient ambient;
  std::string source;             // the scene file, for messages and headers
  // What building the scene warned about (an MTL's Ks scaled down, clamped
  // texels). build_scene() prints nothing: the caller prints these on
  // stderr once its own checks have passed, so that bad input found after
  // building still prints exactly one line (print_warnings in scene_loader.h).
  std::vector<std::string> warnings;
  std::vector<InputFileRecord> input_files;

  // Builds the acceleration structure and hands lights the scene bounds.
  // After commit() the scene is read-only.
  void commit();

  std::optional<SurfaceHit> intersect(const Ray& ray) const;
  // Closest hits for a tile's worth of rays.
  void intersect(std::span<const Ray> rays, std::span<std::optional<SurfaceHit>> hits) const;
  // The same queries for the tile renderer's camera rays, each hit built in
  // place in hits[i] (no optional to copy): found[i] = 1 when rays[i] hit
  // something, else 0 and hits[i] is left as it was. Unless `all_tangents`,
  // a hit's dpdu is computed only where its material needs a shading frame
  // (Bsdf::constant_value() is empty) and is not written elsewhere: the
  // delta lights of a constant material need only the normals.
  // Triangle hits (the common case) are built four at a time
  // (scene_hits.cpp), to the same bits as one at a time.
  void intersect(std::span<const Ray> rays, std::span<SurfaceHit> hits, std::span<uint8_t> found,
                 bool all_tangents) const;
  // The hit records of raw hits (trace_closest's, each with its ray), built
  // as the in-place intersect above builds them: found[i] = raw[i].hit(),
  // hits[i] written where found.
  void surface_hits(std::span<const Ray> rays, std::span<const RayHit> raw, std::span<SurfaceHit> hits,
                    std::span<uint8_t> found, bool all_tangents) const;
  // True when something blocks the segment from sp.p along wi up to dist
  // (dist = infinity: the whole ray). The origin is offset off the surface.
  bool occluded(const ShadingPoint& sp, Vec3 wi, float dist) const;
  // Any-hit queries for a batch of rays (the render loop's deferred shadow
  // rays) in 16-wide packets: blocked[i] = 1 when something blocks rays[i].
  void occluded(std::span<const Ray> rays, std::span<uint8_t> blocked) const;
  // The same for rays already in packet layout (EmbreeScene::occluded):
  // the first `count` rays of `packets`.
  void occluded(std::span<RayLanes16> packets, size_t count, std::span<uint8_t> blocked) const;
  // Closest hits for a batch of incoherent rays (a round's direction
  // samples, in 16-wide packets), as raw records: the caller builds a
  // SurfaceHit (surface_hit) only where the next stage needs one, and
  // light_of tells which hits are an emitter's surface without building
  // anything.
  void trace_closest(std::span<const Ray> rays, std::span<RayHit> hits) const;
  SurfaceHit surface_hit(const Ray& ray, const RayHit& hit) const;
  int light_of(const RayHit& hit) const { return surfaces[hit.geom_id].light; }
  // Rays traced so far (EmbreeScene::ray_counts), and the seconds commit()
  // took to build the acceleration structure.
  RayCounts ray_counts() const;
  double build_seconds() const;
  // Embree's kernels (EmbreeScene::kernels) and whether they are the pinned,
  // machine-independent ones.
  const char* ray_kernels() const;
  bool ray_kernels_pinned() const;
  // The ray occluded() traces: from sp offset off the surface towards the
  // point sp.p + dist wi, ending just short of it (tfar = 0 when nothing is
  // left to test); for dist = infinity, the ray along wi.
  // Inline: the delta lights' batch builds one per hit.
  Ray shadow_ray(const ShadingPoint& sp, Vec3 wi, float dist) const;
  // Ray leaving sp along wi with its origin offset off the surface.
  Ray spawn_ray(const ShadingPoint& sp, Vec3 wi) const;

  // The lights that are environments (seen by rays that escape).
  std::span<const int> environment_lights() const { return m_environment_lights; }
  // The acceleration structure itself, for the tests and benchmarks of
  // src/accel/; radiant's own code goes through the queries above.
  const EmbreeScene& accel() const { return *m_accel; }

 private:
  // tangent = false leaves out.dpdu as it was.
  void make_hit(const Ray& ray, const RayHit& hit, SurfaceHit& out, bool tangent = true) const;
  // Closest hits of `rays` in 16-wide packets, a chunk at a time on the
  // stack; build(i, raw) gets ray i's raw record.
  template <typename Build>
  void intersect_chunks(std::span<const Ray> rays, Build&& build) const;
  // How a surface's hits are built (set by commit()): four at a time for
  // triangles, except where a tangent is asked of a mesh whose dpdu comes
  // from its uvs; else (spheres) one at a time by make_hit.
  enum class HitPath : uint8_t { One, Four, FourWithoutTangent };
  // The hit records of up to 64 rays from their packets' lanes.
  void build_hits(std::span<const Ray> rays, std::span<const HitLanes16> lanes, std::span<SurfaceHit> hits,
                  std::span<uint8_t> found, bool all_tangents) const;

  std::unique_ptr<EmbreeScene> m_accel;
  std::vector<int> m_environment_lights;
  std::vector<uint8_t> m_needs_frame;  // per material: !constant_value()
  std::vector<HitPath> m_hit_paths;     // per surface
};

inline Ray Scene::spawn_ray(const ShadingPoint& sp, Vec3 wi) const {
  Ray r;
  r.o = offset_ray_origin(sp.p, sp.ng, glm::dot(wi, sp.ng) >= 0.0f ? 1.0f : -1.0f);
  r.d = wi;
  return r;
}

inline Ray Scene::shadow_ray(const ShadingPoint& sp, Vec3 wi, float dist) const {
  Ray r = spawn_ray(sp, wi);
  if (std::isinf(dist)) return r;
  // Aim from the offset origin at the sampled point itself: a ray along wi
  // from the offset origin would run parallel to the segment, off it by the
  // offset, and meet a planar light's own surface before the point when it
  // grazes the light. Stop short of the point so that surface does not
  // shadow it: by a relative margin, and by more than the point's own
  // round-off far from the origin.
  const Vec3 target = sp.p + dist * wi;
  const Vec3 to_point = target - r.o;
  const float length = glm::length(to_point);
  if (!(length > 0.0f)) {
    r.tfar = 0.0f;
    return r;
  }
  r.d = to_point / length;
  r.tfar = std::max(length * (1.0f - 1e-4f) - std::max(1e-5f, kRelativeRayOffset * max_abs_component(target)), 0.0f);
  return r;
}

}  // namespace radiant
