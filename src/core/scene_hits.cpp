// The camera hits of a tile round as a batch: Embree's 16-wide packets
// come back as lanes (HitLanes16, no RayHit per ray), and the triangle
// hits, most of a mesh scene's, are built four at a time; spheres, and
// meshes whose tangent comes from their uvs where one is asked for, one at
// a time by Scene::make_hit.
//
// Four at a time means make_hit's operations on four lanes in make_hit's
// order, as the glm functions it calls form them (glm 0.9.9): b0 =
// (1 - b1) - b2; p = (b0 v0 + b1 v1) + b2 v2 per axis; cross(e1, e2) =
// (e1.y e2.z - e2.y e1.z, e1.z e2.x - e2.z e1.x, e1.x e2.y - e2.x e1.y);
// dot(a, b) = (a.x b.x + a.y b.y) + a.z b.z; normalize(n) = n (1 / sqrt(n.n));
// the interpolated normal n / sqrt(n.n), axis by axis; negation flips the
// sign bit. The build has no FMA contraction
// (-ffp-contract=off where the ISA has FMA, none on the x86-64 baseline) and
// SSE square roots and divisions are correctly rounded in any width, so
// every lane is the scalar record to the bit (BatchQueries tests).
#include <radiant/scene.h>

#include <array>
#include <cstddef>
#include <cstring>

#if defined(__SSE2__)
#include <emmintrin.h>
#include <xmmintrin.h>
#endif

namespace radiant {

namespace {

// triangle_hits4 writes p, ng, ns and ng_light as 12 consecutive floats.
static_assert(offsetof(SurfaceHit, p) == 0 && offsetof(SurfaceHit, ng) == 12 && offsetof(SurfaceHit, ns) == 24 &&
              offsetof(SurfaceHit, ng_light) == 36 && sizeof(Vec3) == 12);

// Hits per chunk: four packets on the stack.
constexpr size_t kChunkPackets = 4;
constexpr size_t kChunk = kChunkPackets * HitLanes16::kWidth;

// A hit waiting to be built four at a time: its index in the chunk, its
// material and whether it needs its tangent.
struct WideHit {
  uint32_t index;
  int bsdf;
  bool tangent;
};

#if defined(__SSE2__)
inline __m128 dot3(const __m128 a[3], const __m128 b[3]) {
  return _mm_add_ps(_mm_add_ps(_mm_mul_ps(a[0], b[0]), _mm_mul_ps(a[1], b[1])), _mm_mul_ps(a[2], b[2]));
}

// Four hits (group[0..3], which may repeat a hit) by lane: the corners,
// the vertex normals (where any of the four meshes has them), Embree's
// (u, v) and the ray directions.
struct Quad {
  __m128 v[3][3];   // [corner][axis]
  __m128 vn[3][3];  // [corner][axis], when has_normals
  __m128 u1, u2;
  __m128 dir[3];
  bool has_normals;
};

// Lane k's value is *at[k] + offset floats. Four loads and shuffles in
// registers: four scalar stores read back as one vector would stall on
// store forwarding (about 12 cycles each).
inline __m128 by_lane(const float* const (&at)[4], int offset) {
  return _mm_setr_ps(at[0][offset], at[1][offset], at[2][offset], at[3][offset]);
}

// A mesh without vertex normals reads zeros, whose interpolation has no
// length: triangle_hits4 then keeps ns = ng, as make_hit does for such a mesh.
void gather4(const Scene& scene, std::span<const Ray> rays, std::span<const HitLanes16> lanes, const WideHit* group,
             Quad& q) {
  static const Vec3 kNoNormal(0.0f);
  const float* corner[3][4];
  const float* normal[3][4];
  const float *u[4], *v[4], *d[4];
  q.has_normals = false;
  for (int k = 0; k < 4; ++k) {
    const uint32_t i = group[k].index;
    const HitLanes16& packet = lanes[i / HitLanes16::kWidth];
    const uint32_t lane = i % HitLanes16::kWidth;
    const TriangleMesh& m = *scene.surfaces[packet.geom_id[lane]].mesh;
    const uint32_t* idx = &m.indices[3 * size_t(packet.prim_id[lane])];
    q.has_normals |= !m.normals.empty();
    for (int c = 0; c < 3; ++c) {
      corner[c][k] = &m.positions[idx[c]].x;
      normal[c][k] = m.normals.empty() ? &kNoNormal.x : &m.normals[idx[c]].x;
    }
    u[k] = &packet.u[lane];
    v[k] = &packet.v[lane];
    d[k] = &rays[i].d.x;
  }
  for (int c = 0; c < 3; ++c)
    for (int a = 0; a < 3; ++a) {
      q.v[c][a] = by_lane(corner[c], a);
      if (q.has_normals) q.vn[c][a] = by_lane(normal[c], a);
    }
  q.u1 = by_lane(u, 0);
  q.u2 = by_lane(v, 0);
  for (int a = 0; a < 3; ++a) q.dir[a] = by_lane(d, a);
}

// make_hit's triangle branch and facing flips for the four hits of `group`.
void triangle_hits4(const Scene& scene, std::span<const Ray> rays, std::span<const HitLanes16> lanes,
                    const WideHit* group, std::span<SurfaceHit> hits) {
  Quad q;
  gather4(scene, rays, lanes, group, q);
  // Point, edges, geometric normal.
  const __m128 u0 = _mm_sub_ps(_mm_sub_ps(_mm_set1_ps(1.0f), q.u1), q.u2);
  const auto interpolate = [&](const __m128 (&corners)[3][3], int a) {
    return _mm_add_ps(_mm_add_ps(_mm_mul_ps(u0, corners[0][a]), _mm_mul_ps(q.u1, corners[1][a])),
                      _mm_mul_ps(q.u2, corners[2][a]));
  };
  __m128 p[3], e1[3], e2[3], n[3], ng[3], ns[3];
  for (int a = 0; a < 3; ++a) {
    p[a] = interpolate(q.v, a);
    e1[a] = _mm_sub_ps(q.v[1][a], q.v[0][a]);
    e2[a] = _mm_sub_ps(q.v[2][a], q.v[0][a]);
  }
  n[0] = _mm_sub_ps(_mm_mul_ps(e1[1], e2[2]), _mm_mul_ps(e2[1], e1[2]));
  n[1] = _mm_sub_ps(_mm_mul_ps(e1[2], e2[0]), _mm_mul_ps(e2[2], e1[0]));
  n[2] = _mm_sub_ps(_mm_mul_ps(e1[0], e2[1]), _mm_mul_ps(e2[0], e1[1]));
  const __m128 inv = _mm_div_ps(_mm_set1_ps(1.0f), _mm_sqrt_ps(dot3(n, n)));
  for (int a = 0; a < 3; ++a) ns[a] = ng[a] = _mm_mul_ps(n[a], inv);
  // The shading normal: the interpolated one divided by its length where
  // that is positive, else ng.
  if (q.has_normals) {
    __m128 sn[3];
    for (int a = 0; a < 3; ++a) sn[a] = interpolate(q.vn, a);
    const __m128 length = _mm_sqrt_ps(dot3(sn, sn));
    const __m128 use_sn = _mm_cmpgt_ps(length, _mm_setzero_ps());
    for (int a = 0; a < 3; ++a)
      ns[a] = _mm_or_ps(_mm_and_ps(use_sn, _mm_div_ps(sn[a], length)), _mm_andnot_ps(use_sn, ng[a]));
  }
  // Face the ray: ng against the direction, then ns against the flipped ng.
  const __m128 sign = _mm_set1_ps(-0.0f);
  const __m128 flip_g = _mm_and_ps(_mm_cmpgt_ps(dot3(ng, q.dir), _mm_setzero_ps()), sign);
  __m128 ng_faced[3];
  for (int a = 0; a < 3; ++a) ng_faced[a] = _mm_xor_ps(ng[a], flip_g);
  const __m128 flip_s = _mm_and_ps(_mm_cmplt_ps(dot3(ns, ng_faced), _mm_setzero_ps()), sign);
  // Transposed back, lane k's p, ng, ns and ng_light are the record's
  // first 48 bytes: three 16-byte stores per hit.
  __m128 head[4] = {p[0], p[1], p[2], ng_faced[0]};
  __m128 middle[4] = {ng_faced[1], ng_faced[2], _mm_xor_ps(ns[0], flip_s), _mm_xor_ps(ns[1], flip_s)};
  __m128 tail[4] = {_mm_xor_ps(ns[2], flip_s), ng[0], ng[1], ng[2]};
  _MM_TRANSPOSE4_PS(head[0], head[1], head[2], head[3]);
  _MM_TRANSPOSE4_PS(middle[0], middle[1], middle[2], middle[3]);
  _MM_TRANSPOSE4_PS(tail[0], tail[1], tail[2], tail[3]);
  alignas(16) float edge[3][4];
  for (int a = 0; a < 3; ++a) _mm_store_ps(edge[a], e1[a]);
  // Scatter into the records.
  for (int k = 0; k < 4; ++k) {
    const uint32_t i = group[k].index;
    const HitLanes16& packet = lanes[i / HitLanes16::kWidth];
    const uint32_t lane = i % HitLanes16::kWidth;
    const Surface& s = scene.surfaces[packet.geom_id[lane]];
    SurfaceHit& h = hits[i];
    float* front = &h.p.x;
    _mm_storeu_ps(front, head[k]);
    _mm_storeu_ps(front + 4, middle[k]);
    _mm_storeu_ps(front + 8, tail[k]);
    h.t = packet.t[lane];
    h.surface = packet.geom_id[lane];
    h.prim = packet.prim_id[lane];
    h.bary = Vec2(packet.u[lane], packet.v[lane]);
    h.light = s.light;
    h.bsdf = group[k].bsdf >= 0 ? scene.bsdfs[group[k].bsdf].get() : nullptr;
    if (group[k].tangent)
      h.dpdu = glm::dot(s.tangent, s.tangent) > 0.0f ? s.tangent : Vec3(edge[0][k], edge[1][k], edge[2][k]);
  }
}
#endif

}  // namespace

void Scene::build_hits(std::span<const Ray> rays, std::span<const HitLanes16> lanes, std::span<SurfaceHit> hits,
                       std::span<uint8_t> found, bool all_tangents) const {
  std::array<WideHit, kChunk> wide;
  size_t wide_count = 0;
  for (size_t i = 0; i < rays.size(); ++i) {
    const HitLanes16& packet = lanes[i / HitLanes16::kWidth];
    const size_t lane = i % HitLanes16::kWidth;
    const unsigned geom = packet.geom_id[lane];
    found[i] = geom != RayHit::kNoHit;
    if (!found[i]) continue;
    const int b = surfaces[geom].bsdf_of(packet.prim_id[lane]);
    const bool tangent = all_tangents || (b >= 0 && m_needs_frame[b]);
    const HitPath path = m_hit_paths[geom];
#if defined(__SSE2__)
    if (path == HitPath::Four || (path == HitPath::FourWithoutTangent && !tangent)) {
      wide[wide_count++] = {uint32_t(i), b, tangent};
      continue;
    }
#endif
    RayHit rh;
    rh.t = packet.t[lane];
    rh.geom_id = geom;
    rh.prim_id = packet.prim_id[lane];
    rh.uv = Vec2(packet.u[lane], packet.v[lane]);
    make_hit(rays[i], rh, hits[i], tangent);
  }
#if defined(__SSE2__)
  // A last group of fewer than four repeats its last hit.
  for (size_t g = 0; g < wide_count; g += 4) {
    for (size_t k = wide_count; k < g + 4; ++k) wide[k] = wide[wide_count - 1];
    triangle_hits4(*this, rays, lanes, &wide[g], hits);
  }
#endif
}

void Scene::intersect(std::span<const Ray> rays, std::span<SurfaceHit> hits, std::span<uint8_t> found,
                      bool all_tangents) const {
  std::array<HitLanes16, kChunkPackets> lanes;
  for (size_t first = 0; first < rays.size(); first += kChunk) {
    const size_t n = std::min(kChunk, rays.size() - first);
    m_accel->intersect(rays.subspan(first, n), lanes, true);
    build_hits(rays.subspan(first, n), lanes, hits.subspan(first, n), found.subspan(first, n), all_tangents);
  }
}

void Scene::surface_hits(std::span<const Ray> rays, std::span<const RayHit> raw, std::span<SurfaceHit> hits,
                         std::span<uint8_t> found, bool all_tangents) const {
  std::array<HitLanes16, kChunkPackets> lanes;
  for (size_t first = 0; first < rays.size(); first += kChunk) {
    const size_t n = std::min(kChunk, rays.size() - first);
    for (size_t i = 0; i < n; ++i) {
      const RayHit& rh = raw[first + i];
      HitLanes16& packet = lanes[i / HitLanes16::kWidth];
      const size_t lane = i % HitLanes16::kWidth;
      packet.t[lane] = rh.t;
      packet.u[lane] = rh.uv.x;
      packet.v[lane] = rh.uv.y;
      packet.geom_id[lane] = rh.geom_id;
      packet.prim_id[lane] = rh.prim_id;
    }
    build_hits(rays.subspan(first, n), lanes, hits.subspan(first, n), found.subspan(first, n), all_tangents);
  }
}

}  // namespace radiant
