#include <radiant/scene.h>

#include <array>

namespace radiant {

Vec3 TriangleMesh::face_normal(size_t tri) const {
  const Vec3 a = vertex(tri, 0), b = vertex(tri, 1), c = vertex(tri, 2);
  const Vec3 n = glm::cross(b - a, c - a);
  const float len = glm::length(n);
  return len > 0.0f ? n / len : Vec3(0.0f, 0.0f, 1.0f);
}

float TriangleMesh::area(size_t tri) const {
  const Vec3 a = vertex(tri, 0), b = vertex(tri, 1), c = vertex(tri, 2);
  return 0.5f * glm::length(glm::cross(b - a, c - a));
}

void TriangleMesh::compute_vertex_normals() {
  // The unnormalised cross product weights each face by twice its area.
  std::vector<Vec3> sum(vertex_count(), Vec3(0.0f));
  for (size_t tri = 0; tri < triangle_count(); ++tri) {
    const Vec3 a = vertex(tri, 0), b = vertex(tri, 1), c = vertex(tri, 2);
    const Vec3 n = glm::cross(b - a, c - a);
    for (int k = 0; k < 3; ++k) sum[indices[3 * tri + k]] += n;
  }
  normals.resize(vertex_count());
  for (size_t i = 0; i < sum.size(); ++i) {
    const float len = glm::length(sum[i]);
    normals[i] = len > 0.0f ? sum[i] / len : Vec3(0.0f, 1.0f, 0.0f);
  }
}

void TriangleMesh::finish() { positions.push_back(Vec3(0.0f)); }

Scene::Scene() = default;
Scene::~Scene() = default;
Scene::Scene(Scene&&) noexcept = default;
Scene& Scene::operator=(Scene&&) noexcept = default;

void Scene::commit() {
  m_accel = std::make_unique<EmbreeScene>();
  Vec3 lo(kInfinity), hi(-kInfinity);
  for (Surface& s : surfaces) {
    const unsigned mask = s.light >= 0 ? (kMaskSurface | kMaskEmitter) : kMaskSurface;
    if (s.kind == Surface::Kind::Triangles) {
      m_accel->add_triangles(s.mesh->positions, s.mesh->indices, mask);
      for (size_t i = 0; i < s.mesh->vertex_count(); ++i) {
        lo = glm::min(lo, s.mesh->positions[i]);
        hi = glm::max(hi, s.mesh->positions[i]);
      }
    } else {
      m_accel->add_sphere(s.center, s.radius, mask);
      lo = glm::min(lo, s.center - Vec3(s.radius));
      hi = glm::max(hi, s.center + Vec3(s.radius));
    }
  }
  m_accel->commit();
  // The bounding sphere of all surfaces, for the lights that need it.
  Vec3 bounds_center(0.0f);
  float bounds_radius = 1.0f;
  if (lo.x <= hi.x) {
    bounds_center = 0.5f * (lo + hi);
    bounds_radius = std::max(0.5f * glm::length(hi - lo), 1e-3f);
  }
  m_needs_frame.clear();
  for (const auto& b : bsdfs) m_needs_frame.push_back(!b->constant_value().has_value());
  m_hit_paths.clear();
  for (const Surface& s : surfaces) {
    HitPath path = HitPath::One;
    if (s.kind == Surface::Kind::Triangles) {
      const bool uv_tangent = !s.mesh->uvs.empty() && !(glm::dot(s.tangent, s.tangent) > 0.0f);
      path = uv_tangent ? HitPath::FourWithoutTangent : HitPath::Four;
    }
    m_hit_paths.push_back(path);
  }
  m_environment_lights.clear();
  for (size_t i = 0; i < lights.size(); ++i) {
    lights[i]->set_scene_bounds(bounds_center, bounds_radius);
    if (lights[i]->is_environment()) m_environment_lights.push_back(static_cast<int>(i));
  }
}


// Built in place (the caller's record), with no square root it can skip:
// whether a surface has a tangent hint is a squared length against 0.
void Scene::make_hit(const Ray& ray, const RayHit& rh, SurfaceHit& h, bool tangent) const {
  const Surface& s = surfaces[rh.geom_id];
  const bool has_tangent = glm::dot(s.tangent, s.tangent) > 0.0f;
  h.t = rh.t;
  h.surface = rh.geom_id;
  h.prim = rh.prim_id;
  h.bary = rh.uv;
  h.light = s.light;
  const int b = s.bsdf_of(rh.prim_id);
  h.bsdf = b >= 0 ? bsdfs[b].get() : nullptr;
  if (s.kind == Surface::Kind::Sphere) {
    // Exact sphere normal; the point is projected back onto the sphere.
    const Vec3 p = ray.o + rh.t * ray.d;
    const Vec3 n = glm::normalize(p - s.center);
    h.p = s.center + s.radius * n;
    h.ng = h.ns = h.ng_light = n;
    // Tangent along increasing longitude about the y axis, unless the scene
    // gave one.
    if (tangent) h.dpdu = has_tangent ? s.tangent : glm::cross(Vec3(0, 1, 0), n);
  } else {
    const TriangleMesh& m = *s.mesh;
    const uint32_t* idx = &m.indices[3 * rh.prim_id];
    const float b1 = rh.uv.x, b2 = rh.uv.y, b0 = 1.0f - b1 - b2;
    const Vec3 v0 = load_vec3(m.positions[idx[0]]), v1 = load_vec3(m.positions[idx[1]]), v2 = load_vec3(m.positions[idx[2]]);
    h.p = b0 * v0 + b1 * v1 + b2 * v2;
    h.ng = h.ng_light = glm::normalize(glm::cross(v1 - v0, v2 - v0));
    h.ns = h.ng;
    if (!m.normals.empty()) {
      const Vec3 n = b0 * load_vec3(m.normals[idx[0]]) + b1 * load_vec3(m.normals[idx[1]]) + b2 * load_vec3(m.normals[idx[2]]);
      const float len = glm::length(n);
      if (len > 0.0f) h.ns = n / len;
    }
    if (tangent) h.dpdu = has_tangent ? s.tangent : v1 - v0;
    if (tangent && !m.uvs.empty() && !has_tangent) {
      // dp/du from the triangle's uv parameterisation where it is not degenerate.
      const Vec2 duv1 = m.uvs[idx[1]] - m.uvs[idx[0]], duv2 = m.uvs[idx[2]] - m.uvs[idx[0]];
      const float det = duv1.x * duv2.y - duv1.y * duv2.x;
      if (std::abs(det) > 1e-12f) h.dpdu = (duv2.y * (v1 - v0) - duv1.y * (v2 - v0)) / det;
    }
  }
  // Face the side the ray arrived from.
  if (glm::dot(h.ng, ray.d) > 0.0f) h.ng = -h.ng;
  if (glm::dot(h.ns, h.ng) < 0.0f) h.ns = -h.ns;
}

SurfaceHit Scene::surface_hit(const Ray& ray, const RayHit& hit) const {
  SurfaceHit h;
  make_hit(ray, hit, h);
  return h;
}

std::optional<SurfaceHit> Scene::intersect(const Ray& ray) const {
  const RayHit rh = m_accel->intersect(ray);
  if (!rh.hit()) return std::nullopt;
  std::optional<SurfaceHit> h(std::in_place);
  make_hit(ray, rh, *h);
  return h;
}

template <typename Build>
void Scene::intersect_chunks(std::span<const Ray> rays, Build&& build) const {
  // Coherent rays (a tile's camera rays) in 16-wide packets, the fastest of
  // Embree's interfaces for them (bench/ceiling_bench.cpp), through a small
  // buffer on the stack.
  constexpr size_t kChunk = 64;
  std::array<RayHit, kChunk> raw;
  for (size_t first = 0; first < rays.size(); first += kChunk) {
    const size_t n = std::min(kChunk, rays.size() - first);
    m_accel->intersect(rays.subspan(first, n), std::span<RayHit>(raw.data(), n), TraceMode::Packet16, true);
    for (size_t i = 0; i < n; ++i) build(first + i, raw[i]);
  }
}

void Scene::intersect(std::span<const Ray> rays, std::span<std::optional<SurfaceHit>> hits) const {
  intersect_chunks(rays, [&](size_t i, const RayHit& rh) {
    if (rh.hit()) {
      make_hit(rays[i], rh, hits[i].emplace());
    } else {
      hits[i].reset();
    }
  });
}

void Scene::trace_closest(std::span<const Ray> rays, std::span<RayHit> hits) const {
  // In Embree's 16-wide packets, as the camera rays: twice the single-ray
  // rate on the ceiling bench's Monte Carlo scenes even for incoherent
  // rays. The hits agree with intersect(ray)'s (EmbreeScene.TraceModes
  // tolerances; to the bit in every scene of scenes/, docs/performance.md).
  m_accel->intersect(rays, hits, TraceMode::Packet16, false);
}

void Scene::occluded(std::span<const Ray> rays, std::span<uint8_t> blocked) const {
  m_accel->occluded(rays, blocked, TraceMode::Packet16);
}

void Scene::occluded(std::span<RayLanes16> packets, size_t count, std::span<uint8_t> blocked) const {
  m_accel->occluded(packets, count, blocked);
}

RayCounts Scene::ray_counts() const { return m_accel->ray_counts(); }

double Scene::build_seconds() const { return m_accel->build_seconds(); }
const char* Scene::ray_kernels() const { return m_accel->kernels(); }
bool Scene::ray_kernels_pinned() const { return m_accel->kernels_pinned(); }

bool Scene::occluded(const ShadingPoint& sp, Vec3 wi, float dist) const {
  const Ray r = shadow_ray(sp, wi, dist);
  if (!(r.tfar > r.tnear)) return false;
  return m_accel->occluded(r);
}

}  // namespace radiant
