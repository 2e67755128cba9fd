// Flat, Gouraud and Phong shading (classic.h); the toon mode is in
// classic_toon.cpp, the automatic ambient term in ambient.cpp.
#include "integrators/classic.h"

namespace radiant {

namespace {
// A vertex whose normal faces away from the camera (common on the silhouette
// of a coarse mesh) is lit with the view direction moved up to this cosine
// above its horizon, so that its diffuse term keeps its value (the lecture's
// diffuse term does not depend on the viewer) instead of dropping to zero.
constexpr float kMinVertexViewCos = 1e-3f;
}  // namespace

ClassicIntegrator::ClassicIntegrator(const Scene& scene, const RenderOptions& options)
    : m_scene(scene), m_options(options) {
  // The lights the local models evaluate, stand-ins for the extended ones.
  Rgb stand_in_ambient(0.0f);
  for (const auto& light : scene.lights) {
    if (light->is_delta()) {
      m_lights.push_back(light.get());
      continue;
    }
    StandIn s = light->stand_in();
    stand_in_ambient += s.ambient;
    for (auto& l : s.lights) {
      m_lights.push_back(l.get());
      m_stand_ins.push_back(std::move(l));
    }
  }
  switch (scene.ambient.mode) {
    case AmbientMode::None: break;
    case AmbientMode::Constant: m_ambient = scene.ambient.value; break;
    case AmbientMode::Auto: m_ambient = auto_ambient(scene, m_lights); break;
  }
  m_ambient += stand_in_ambient;
}

Vec3 ClassicIntegrator::view_direction(Vec3 p) const {
  if (m_scene.camera.desc().projection == Projection::Orthographic) return -m_scene.camera.forward();
  const Vec3 d = m_scene.camera.position() - p;
  const float len = glm::length(d);
  return len > 0.0f ? d / len : -m_scene.camera.forward();
}

Rgb ClassicIntegrator::local_model(Vec3 p, Vec3 n, Vec3 ng, Vec3 tangent, Vec3 wo, const Bsdf& bsdf) const {
  const Frame frame = Frame::from_normal_tangent(n, tangent);
  const ShadingPoint sp{p, n, ng};
  const Vec3 wo_local = frame.to_local(wo);
  Rgb sum(0.0f);
  for (const Light* light : m_lights)
    sum += delta_light_radiance(m_scene, *light, sp, frame, wo_local, bsdf, m_options.shadows);
  return sum;
}

Rgb ClassicIntegrator::li(const Ray& ray, const std::optional<SurfaceHit>& hit, Sampler&) const {
  if (!hit || !hit->bsdf) return emitted_radiance(m_scene, ray, hit);
  return shade(ray, *hit);
}

Rgb ClassicIntegrator::shade(const Ray& ray, const SurfaceHit& hit) const {
  const Rgb ambient = hit.bsdf->diffuse_albedo() * m_ambient;
  switch (m_options.shading) {
    case ShadingMode::Flat: return shade_flat(ray, hit) + ambient;
    case ShadingMode::Gouraud: return shade_gouraud(ray, hit) + ambient;
    case ShadingMode::Toon: return shade_toon(ray, hit);  // adds the ambient itself
    case ShadingMode::Phong:
    case ShadingMode::Reference: break;
  }
  return shade_phong(ray, hit) + ambient;
}

Rgb ClassicIntegrator::shade_flat(const Ray& ray, const SurfaceHit& hit) const {
  const Surface& surface = m_scene.surfaces[hit.surface];
  if (surface.kind != Surface::Kind::Triangles) return shade_phong(ray, hit);  // true sphere: per pixel
  // The centroid, its face normal (hit.ng: built from the three vertices
  // alone and turned to the side the camera sees, so the same everywhere on
  // the triangle) and the view direction from the camera to the centroid.
  const TriangleMesh& mesh = *surface.mesh;
  const Vec3 c = (mesh.vertex(hit.prim, 0) + mesh.vertex(hit.prim, 1) + mesh.vertex(hit.prim, 2)) / 3.0f;
  return local_model(c, hit.ng, hit.ng, hit.dpdu, view_direction(c), *hit.bsdf);
}

Rgb ClassicIntegrator::shade_gouraud(const Ray& ray, const SurfaceHit& hit) const {
  const Surface& surface = m_scene.surfaces[hit.surface];
  if (surface.kind != Surface::Kind::Triangles) return shade_phong(ray, hit);  // true sphere: per pixel
  const TriangleMesh& mesh = *surface.mesh;
  // The model at each vertex, with its vertex normal on the side the camera
  // sees and the view direction from the camera to the vertex.
  Rgb colour[3];
  for (int k = 0; k < 3; ++k) {
    const uint32_t index = mesh.indices[3 * size_t(hit.prim) + k];
    const Vec3 p = mesh.positions[index];
    Vec3 n = mesh.normals.empty() ? hit.ng : mesh.normals[index];
    if (glm::dot(n, hit.ng) < 0.0f) n = -n;
    Vec3 wo = view_direction(p);
    const float cos_view = glm::dot(wo, n);
    if (cos_view < kMinVertexViewCos) wo = glm::normalize(wo + (kMinVertexViewCos - cos_view) * n);
    colour[k] = local_model(p, n, n, hit.dpdu, wo, *hit.bsdf);
  }
  // Blended with Embree's barycentrics: p = (1-u-v) v0 + u v1 + v v2.
  const float u = hit.bary.x, v = hit.bary.y;
  return (1.0f - u - v) * colour[0] + u * colour[1] + v * colour[2];
}

std::string stand_in_summary(const Scene& scene) {
  // Each description once, in order, with how many lights use it.
  std::vector<std::pair<std::string, int>> used;
  for (const auto& light : scene.lights) {
    if (light->is_delta()) continue;
    const std::string d = light->stand_in().description;
    auto it = std::find_if(used.begin(), used.end(), [&](const auto& u) { return u.first == d; });
    if (it == used.end()) used.emplace_back(d, 1);
    else ++it->second;
  }
  std::string s;
  for (const auto& [description, count] : used) {
    if (!s.empty()) s += "; ";
    s += (count > 1 ? std::to_string(count) + " x " : std::string()) + description;
  }
  return s;
}

Rgb ClassicIntegrator::shade_phong(const Ray& ray, const SurfaceHit& hit) const {
  // Exactly the reference's delta-light term: the interpolated (or exact
  // sphere) normal, the hit point and the ray's own view direction.
  return local_model(hit.p, hit.ns, hit.ng, hit.dpdu, -ray.d, *hit.bsdf);
}

}  // namespace radiant
