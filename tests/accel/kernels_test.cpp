// radiant pins Embree's kernels to AVX2, so that the same binary traces the
// same hits (and renders the same pixels) on every CPU with AVX2: Embree's
// SSE4.2, AVX2 and AVX-512 kernels round differently.
#include <radiant/embree_scene.h>
#include <radiant/hash.h>
#include <radiant/render.h>
#include <radiant/sampling.h>

#include <gtest/gtest.h>

#include <bit>
#include <cstring>
#include <vector>

#include "support/bare_embree.h"
#include "support/scene_support.h"

namespace radiant {
namespace {

// A UV sphere of n x n quads (2 n^2 triangles): many thin triangles, so
// rays meet edges and grazing faces where kernels that round differently
// disagree in the last bits.
struct Mesh {
  std::vector<Vec3> positions;
  std::vector<uint32_t> indices;
};

Mesh sphere_mesh(int n) {
  Mesh m;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) {
      const float theta = kPi * float(i) / float(n), phi = 2.0f * kPi * float(j) / float(n);
      m.positions.emplace_back(std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi));
    }
  m.positions.emplace_back(0.0f);  // Embree may read 16 bytes at the last vertex
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const uint32_t a = uint32_t(i * (n + 1) + j), b = a + 1, c = a + uint32_t(n + 1), d = c + 1;
      m.indices.insert(m.indices.end(), {a, c, b, b, c, d});
    }
  return m;
}

std::vector<Ray> random_rays(int count) {
  std::vector<Ray> rays;
  for (int i = 0; i < count; ++i) {
    const uint64_t h = hash_values(uint32_t(i), 4242u);
    Ray r;
    r.o = 3.0f * square_to_uniform_sphere(Vec2(bits_to_unit_float(uint32_t(h)), bits_to_unit_float(uint32_t(h >> 32))));
    const Vec3 target = 0.9f * square_to_uniform_sphere(
                                   Vec2(bits_to_unit_float(uint32_t(h >> 12)), bits_to_unit_float(uint32_t(h >> 44))));
    r.d = glm::normalize(target - r.o);
    rays.push_back(r);
  }
  return rays;
}

bool same_bits(float a, float b) { return std::bit_cast<uint32_t>(a) == std::bit_cast<uint32_t>(b); }

size_t differing(const std::vector<RayHit>& a, const std::vector<RayHit>& b) {
  size_t n = 0;
  for (size_t i = 0; i < a.size(); ++i)
    n += (a[i].prim_id != b[i].prim_id || !same_bits(a[i].t, b[i].t) || !same_bits(a[i].uv.x, b[i].uv.x) ||
          !same_bits(a[i].uv.y, b[i].uv.y))
             ? 1
             : 0;
  return n;
}

TEST(EmbreeKernels, PinnedToAvx2OnACpuWithAvx2) {
  if (!__builtin_cpu_supports("avx2")) GTEST_SKIP() << "this CPU has no AVX2: Embree chooses";
  const EmbreeScene accel;
  EXPECT_TRUE(accel.kernels_pinned());
  EXPECT_STREQ(accel.kernels(), "avx2");
}

// radiant's hits are bit for bit those of Embree's AVX2 kernels. On a CPU
// with AVX-512, Embree's own choice differs on some of these rays, which is
// what the pin removes (on an AVX2-only CPU the two are the same code).
TEST(EmbreeKernels, HitsAreTheAvx2KernelsBitForBit) {
  if (!__builtin_cpu_supports("avx2")) GTEST_SKIP() << "this CPU has no AVX2";
  const Mesh mesh = sphere_mesh(96);
  const std::vector<Ray> rays = random_rays(20000);
  EmbreeScene accel;
  accel.add_triangles(mesh.positions, mesh.indices, ~0u);
  accel.commit();
  std::vector<RayHit> ours;
  for (const Ray& r : rays) ours.push_back(accel.intersect(r));
  const std::vector<RayHit> avx2 = test::bare_embree_hits("isa=avx2", true, mesh.positions, mesh.indices, rays);
  ASSERT_EQ(avx2.size(), rays.size());
  size_t hit = 0;
  for (const RayHit& h : ours) hit += h.hit() ? 1 : 0;
  EXPECT_GT(hit, rays.size() / 2);
  EXPECT_EQ(differing(ours, avx2), 0u);
  if (__builtin_cpu_supports("avx512f")) {
    const std::vector<RayHit> avx512 = test::bare_embree_hits("isa=avx512", true, mesh.positions, mesh.indices, rays);
    ASSERT_EQ(avx512.size(), rays.size());
    // Not radiant's business, but the reason for the pin: record it.
    RecordProperty("differing_from_avx512", int(differing(avx2, avx512)));
  }
}

TEST(EmbreeKernels, TheHeaderSaysWhichKernelsTraced) {
  const Scene scene = test::scene_from_json(R"({
    "camera": {"position": [0, 3, 0.01], "look_at": [0, 0, 0], "fov_y": 30, "resolution": [4, 4]},
    "materials": {"m": {"type": "lambert", "albedo": 0.5}},
    "shapes": [{"type": "quad", "corner": [-5, 0, -5], "edge_u": [0, 0, 10], "edge_v": [10, 0, 0], "material": "m"}],
    "lights": [{"type": "point", "position": [0, 2, 0], "intensity": 1}]
  })");
  RenderOptions o;
  o.spp = 2;
  o.quiet = true;
  const RenderResult r = render_film(scene, o, Film(4, 4, {}, effective_replicates(o.sampler, o.replicates)));
  const auto m = render_metadata(scene, o, r.film, r.end, r.stats);
  ASSERT_TRUE(m.count("embree_kernels"));
  EXPECT_EQ(m.at("embree_kernels"), scene.ray_kernels());
  if (__builtin_cpu_supports("avx2")) {
    EXPECT_EQ(m.at("embree_kernels"), "avx2");
    for (const std::string& w : render_warnings(scene, o)) EXPECT_EQ(w.find("Embree"), std::string::npos) << w;
  }
}

}  // namespace
}  // namespace radiant
