// A closed mesh seen from inside lets no ray out (docs/performance.md,
// "Robust traversal"). Rays leave a point inside a closed triangle mesh
// (a cube sphere, whose triangles share every edge and vertex) aimed
// exactly at its vertices and at points on its shared edges: the places where
// a non-watertight triangle test lets a ray slip between two triangles.
// The same rays go through radiant's EmbreeScene (RTC_SCENE_FLAG_ROBUST) and
// through bare Embree scenes with and without the flag (support/bare_embree.h:
// to measure what the flag buys). Embree's
// robust test is not perfectly watertight either (embree/embree issue 387):
// measured, it lets at most 1 in 2,100 of these rays out where the default
// test lets out 1 in 11 to 33 (docs/performance.md). So radiant must let out at most
// 1 in 1,000 and at most a twentieth of what the default test lets out.
#include <radiant/embree_scene.h>
#include <radiant/hash.h>
#include <radiant/scene.h>

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <map>
#include <vector>

#include "support/bare_embree.h"

namespace radiant {
namespace {

struct LeakCase {
  const char* name;
  Vec3 center;
  float radius;
};

// A watertight cube sphere: each face of a cube an n x n grid of quads (two
// triangles each), the grid points pushed onto the sphere; a point on an
// edge or corner of the cube is one shared vertex, so no crack is left
// between triangles. (The "tessellation" of a sphere shape is not usable
// here: its seam and south pole repeat vertices whose float positions differ
// slightly, real cracks that let rays out with any triangle test.)
TriangleMesh cube_sphere(const LeakCase& c, int n) {
  TriangleMesh mesh;
  std::map<std::array<int, 3>, uint32_t> index;
  const auto vertex = [&](std::array<int, 3> q) {
    const auto [it, added] = index.try_emplace(q, uint32_t(mesh.positions.size()));
    if (added) {
      const Vec3 p = Vec3(float(q[0]), float(q[1]), float(q[2])) * (2.0f / float(n)) - 1.0f;
      mesh.positions.push_back(c.center + c.radius * glm::normalize(p));
    }
    return it->second;
  };
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side <= n; side += n)
      for (int a = 0; a < n; ++a)
        for (int b = 0; b < n; ++b) {
          uint32_t v[4];
          for (int k = 0; k < 4; ++k) {
            std::array<int, 3> q{};
            q[axis] = side;
            q[(axis + 1) % 3] = a + (k == 1 || k == 2);
            q[(axis + 2) % 3] = b + (k >= 2);
            v[k] = vertex(q);
          }
          mesh.indices.insert(mesh.indices.end(), {v[0], v[1], v[2], v[0], v[2], v[3]});
        }
  mesh.finish();
  return mesh;
}

// Rays from points near the centre at every vertex and at random points of
// every triangle's three edges.
std::vector<Ray> edge_rays(const TriangleMesh& mesh, const LeakCase& c) {
  std::vector<Ray> rays;
  for (size_t t = 0; t < mesh.triangle_count(); ++t)
    for (int e = 0; e < 3; ++e) {
      const Vec3 a = mesh.vertex(t, e), b = mesh.vertex(t, (e + 1) % 3);
      for (uint32_t k = 0; k < 6; ++k) {
        const uint64_t h = hash_values(uint32_t(t), uint32_t(e), k);
        const Vec3 jitter = (Vec3(bits_to_unit_float(uint32_t(h)), bits_to_unit_float(uint32_t(h >> 21)),
                                  bits_to_unit_float(uint32_t(h >> 42))) - 0.5f) * (0.5f * c.radius);
        const float s = k == 0 ? 0.0f : bits_to_unit_float(uint32_t(h >> 11));
        Ray r;
        r.o = c.center + jitter;
        r.d = glm::normalize(a + s * (b - a) - r.o);
        rays.push_back(r);
      }
    }
  return rays;
}

size_t escaping_rays(const TriangleMesh& mesh, const std::vector<Ray>& rays) {
  EmbreeScene accel;
  accel.add_triangles(mesh.positions, mesh.indices, kMaskSurface);
  accel.commit();
  std::vector<RayHit> hits(rays.size());
  accel.intersect(rays, hits, TraceMode::Single);
  size_t escaped = 0;
  for (const RayHit& h : hits) escaped += h.hit() ? 0 : 1;
  return escaped;
}

// The same rays through a bare Embree scene, with or without
// RTC_SCENE_FLAG_ROBUST.
size_t escaping_rays_embree(const TriangleMesh& mesh, const std::vector<Ray>& rays, bool robust) {
  size_t escaped = 0;
  for (const RayHit& h : test::bare_embree_hits(nullptr, robust, mesh.positions, mesh.indices, rays))
    escaped += h.hit() ? 0 : 1;
  return escaped;
}

class Watertight : public ::testing::TestWithParam<LeakCase> {};

TEST_P(Watertight, RobustTraversalKeepsRaysInAClosedMesh) {
  const TriangleMesh mesh = cube_sphere(GetParam(), 24);
  const std::vector<Ray> rays = edge_rays(mesh, GetParam());
  const size_t radiant = escaping_rays(mesh, rays);
  const size_t robust = escaping_rays_embree(mesh, rays, true);
  const size_t plain = escaping_rays_embree(mesh, rays, false);
  std::printf("[ watertight ] %s: %zu rays at edges and vertices escape: %zu (radiant), %zu (Embree with "
              "RTC_SCENE_FLAG_ROBUST), %zu (Embree without)\n", GetParam().name, rays.size(), radiant, robust, plain);
  EXPECT_LE(radiant * 1000, rays.size());
  EXPECT_LT(radiant * 20, plain);
}

INSTANTIATE_TEST_SUITE_P(
    Accel, Watertight,
    ::testing::Values(LeakCase{"unit_at_origin", Vec3(0.0f), 1.0f},
                      LeakCase{"unit_at_1e5", Vec3(1e5f, 1e5f, 1e5f), 1.0f},
                      LeakCase{"large_1e3_at_1e4", Vec3(1e4f, -2e4f, 3e4f), 1e3f},
                      LeakCase{"small_1em3_at_1", Vec3(1.0f, 2.0f, -1.0f), 1e-3f}),
    [](const ::testing::TestParamInfo<LeakCase>& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace radiant
