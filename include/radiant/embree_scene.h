// The one owner of the Embree device and scene. Only src/accel/embree_scene.cpp
// includes Embree; everything else traces through this class. Geometry
// buffers are shared, not copied: they must outlive the EmbreeScene.
#pragma once

#include <radiant/math.h>

#include <memory>
#include <span>

namespace radiant {

// How many queries an EmbreeScene has answered since it was built: closest
// hits (camera and BSDF rays) and any-hit queries (shadow rays).
struct RayCounts {
  uint64_t closest = 0;
  uint64_t occluded = 0;
  uint64_t total() const { return closest + occluded; }
};

// What a ray query returns: geometry and primitive ids in the order the
// geometry was added, the hit distance and Embree's barycentric (u, v) (for a
// triangle (v0, v1, v2): p = (1-u-v) v0 + u v1 + v v2). ng is the
// unnormalised geometric normal Embree reports.
struct RayHit {
  float t = kInfinity;
  unsigned geom_id = kNoHit;
  unsigned prim_id = kNoHit;
  Vec2 uv{0.0f};
  Vec3 ng{0.0f};
  bool hit() const { return geom_id != kNoHit; }
  static constexpr unsigned kNoHit = ~0u;
};

// How a batch of rays is handed to Embree: one call per ray
// (rtcIntersect1 / rtcOccluded1), packets of 8 or 16 consecutive rays
// (rtcIntersect8/16, rtcOccluded8/16), or the whole batch as one stream
// (rtcIntersect1M / rtcOccluded1M). The results are the same; the speed is
// not (bench/ceiling_bench.cpp measures each).
enum class TraceMode { Single, Packet8, Packet16, Stream };
const char* to_string(TraceMode mode);

// The closest hits of one 16-ray packet in structure-of-arrays layout, as
// Embree's packet query returns them (no RayHit record per ray): lane k is
// ray k of the packet; geom_id[k] = RayHit::kNoHit where it escaped, and
// then t, u and v say nothing. The fields are those of RayHit.
struct HitLanes16 {
  static constexpr size_t kWidth = 16;
  alignas(64) float t[kWidth];
  alignas(64) float u[kWidth];
  alignas(64) float v[kWidth];
  alignas(64) unsigned geom_id[kWidth];
  alignas(64) unsigned prim_id[kWidth];
};

// Sixteen rays in Embree's 16-wide packet layout (RTCRay16, field for field:
// src/accel/embree_scene.cpp checks it), written lane by lane where they are
// made (the delta lights' shadow rays) and traced with no copy into a packet
// (EmbreeScene::occluded below). time, id and flags are set once, by the
// constructor (0, the lane, 0), and never change.
struct RayLanes16 {
  static constexpr size_t kWidth = 16;
  alignas(64) float org_x[kWidth];
  float org_y[kWidth], org_z[kWidth], tnear[kWidth];
  float dir_x[kWidth], dir_y[kWidth], dir_z[kWidth], time[kWidth];
  float tfar[kWidth];
  unsigned mask[kWidth], id[kWidth], flags[kWidth];

  RayLanes16();
  void set(size_t lane, const Ray& r) {
    org_x[lane] = r.o.x;
    org_y[lane] = r.o.y;
    org_z[lane] = r.o.z;
    dir_x[lane] = r.d.x;
    dir_y[lane] = r.d.y;
    dir_z[lane] = r.d.z;
    tnear[lane] = r.tnear;
    tfar[lane] = r.tfar;
    mask[lane] = r.mask;
  }
  // The ray in `lane` (tfar as the last query left it).
  Ray ray(size_t lane) const;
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
  // Which of Embree's kernels trace the rays: "avx2" (pinned, the same on
  // every CPU with AVX2, so the pixels do not depend on the machine), or on a
  // CPU without AVX2 a description of Embree's own choice.
  const char* kernels() const;
  bool kernels_pinned() const;

  // Queries answered so far, summed over the threads that asked. Counted in
  // per-thread slots, so counting costs no shared write per ray.
  RayCounts ray_counts() const;

  // Closest hits for a batch of rays. `coherent`: the rays are a tile's
  // camera rays (a hint for Embree's stream and packet traversal).
  void intersect(std::span<const Ray> rays, std::span<RayHit> hits, TraceMode mode = TraceMode::Single,
                 bool coherent = false) const;
  // blocked[i] = 1 when something lies on rays[i] within (tnear, tfar).
  void occluded(std::span<const Ray> rays, std::span<uint8_t> blocked, TraceMode mode = TraceMode::Single) const;
  // Closest hits of rays.size() <= 16 * packets.size() rays in 16-wide
  // packets (the hits TraceMode::Packet16 gives), ray i in lane i % 16 of
  // packets[i / 16]; lanes past the last ray report no hit.
  void intersect(std::span<const Ray> rays, std::span<HitLanes16> packets, bool coherent) const;
  // blocked[i] = 1 when something blocks ray i of the first `count` rays of
  // `packets` (ray i in lane i % 16 of packets[i / 16]): the rays
  // TraceMode::Packet16 would trace, with the same answers, without loading
  // them into packets. Lanes past `count` in the last packet are given its
  // first ray and switched off, as occluded(rays, ...) does; the tfar of a
  // blocked ray becomes -infinity (Embree's mark).
  void occluded(std::span<RayLanes16> packets, size_t count, std::span<uint8_t> blocked) const;
  RayHit intersect(const Ray& ray) const;
  // True when anything lies on the ray within (tnear, tfar).
  bool occluded(const Ray& ray) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> m_impl;
};

}  // namespace radiant
