// "ambient": "auto" (classic.h): c_a as the area-weighted average of the
// diffuse radiance the delta lights reflect from every surface, the
// approximation of the local-illumination lecture for the light that
// interreflection would bring.
#include "integrators/classic.h"

#include <radiant/sampling.h>

namespace radiant {

namespace {

// The diffuse part of a BSDF, eval - eval_specular (sr^-1), so that
// delta_lights_radiance can evaluate it.
class DiffusePart final : public Bsdf {
 public:
  explicit DiffusePart(const Bsdf& bsdf) : m_bsdf(bsdf) {}
  Rgb eval(Vec3 wo, Vec3 wi) const override {
    return glm::max(m_bsdf.eval(wo, wi) - m_bsdf.eval_specular(wo, wi), Rgb(0.0f));
  }
  std::optional<BsdfSample> sample(Vec3, float, Vec2) const override { return std::nullopt; }
  float pdf(Vec3, Vec3) const override { return 0.0f; }
  Rgb diffuse_albedo() const override { return m_bsdf.diffuse_albedo(); }
  std::string name() const override { return m_bsdf.name() + "/diffuse"; }

 private:
  const Bsdf& m_bsdf;
};

// Van der Corput radical inverse in base 2, in [0, 1).
float radical_inverse_2(uint32_t i) {
  i = (i << 16) | (i >> 16);
  i = ((i & 0x00ff00ffu) << 8) | ((i & 0xff00ff00u) >> 8);
  i = ((i & 0x0f0f0f0fu) << 4) | ((i & 0xf0f0f0f0u) >> 4);
  i = ((i & 0x33333333u) << 2) | ((i & 0xccccccccu) >> 2);
  i = ((i & 0x55555555u) << 1) | ((i & 0xaaaaaaaau) >> 1);
  return std::min(float(i) * 0x1p-32f, kOneMinusEpsilon);
}

// The diffuse radiance leaving both faces of the point p (shading normal n,
// geometric normal ng), lit by the delta lights with shadow rays.
Rgb both_faces(const Scene& scene, std::span<const Light* const> lights, Vec3 p, Vec3 n, Vec3 ng, const Bsdf& bsdf) {
  const DiffusePart diffuse(bsdf);
  Rgb sum(0.0f);
  for (const float side : {1.0f, -1.0f}) {
    const Vec3 ns = side * n, gs = side * ng;
    // Viewed along the normal: the diffuse part does not depend on wo.
    const Frame frame = Frame::from_normal(ns);
    const Vec3 wo = frame.to_local(ns);
    for (const Light* light : lights)
      sum += delta_light_radiance(scene, *light, ShadingPoint{p, ns, gs}, frame, wo, diffuse, true);
  }
  return sum;
}

// Point j of n over a surface: (j + 1/2) / n picks the triangle by area and
// places the point along one axis, the radical inverse along the other.
Vec2 stratified_point(int j, int n) { return Vec2((float(j) + 0.5f) / float(n), radical_inverse_2(uint32_t(j))); }

}  // namespace

Rgb auto_ambient(const Scene& scene, int point_budget) {
  std::vector<const Light*> lights;
  for (const auto& light : scene.lights)
    if (light->is_delta()) lights.push_back(light.get());
  return auto_ambient(scene, lights, point_budget);
}

Rgb auto_ambient(const Scene& scene, std::span<const Light* const> lights, int point_budget) {
  // The area of every surface that has a material.
  std::vector<double> areas(scene.surfaces.size(), 0.0);
  double total_area = 0.0;
  for (size_t s = 0; s < scene.surfaces.size(); ++s) {
    const Surface& surface = scene.surfaces[s];
    if (surface.kind == Surface::Kind::Sphere) {
      if (surface.bsdf_of(0) >= 0) areas[s] = 4.0 * kPi * double(surface.radius) * surface.radius;
    } else {
      for (size_t t = 0; t < surface.mesh->triangle_count(); ++t)
        if (surface.bsdf_of(unsigned(t)) >= 0) areas[s] += surface.mesh->area(t);
    }
    total_area += areas[s];
  }
  if (!(total_area > 0.0)) return Rgb(0.0f);

  Vec3d integral(0.0);
  for (size_t s = 0; s < scene.surfaces.size(); ++s) {
    if (!(areas[s] > 0.0)) continue;
    const Surface& surface = scene.surfaces[s];
    const int n = std::max(64, static_cast<int>(std::ceil(point_budget * areas[s] / total_area)));
    Vec3d sum(0.0);
    if (surface.kind == Surface::Kind::Sphere) {
      // Uniform over the sphere.
      const Bsdf& bsdf = *scene.bsdfs[surface.bsdf_of(0)];
      for (int j = 0; j < n; ++j) {
        const Vec3 d = square_to_uniform_sphere(stratified_point(j, n));
        sum += Vec3d(both_faces(scene, lights, surface.center + surface.radius * d, d, d, bsdf));
      }
    } else {
      // Triangles by area, then uniform within the triangle.
      const TriangleMesh& mesh = *surface.mesh;
      std::vector<float> weights(mesh.triangle_count());
      for (size_t t = 0; t < weights.size(); ++t) weights[t] = surface.bsdf_of(unsigned(t)) >= 0 ? mesh.area(t) : 0.0f;
      const Distribution1D by_area(weights);
      for (int j = 0; j < n; ++j) {
        const Vec2 u = stratified_point(j, n);
        float probability, u_rest;
        const int t = by_area.sample_discrete(u.x, &probability, &u_rest);
        const Vec2 b = square_to_uniform_triangle(Vec2(u_rest, u.y));
        const uint32_t* idx = &mesh.indices[3 * size_t(t)];
        const float b0 = 1.0f - b.x - b.y;
        const Vec3 p = b0 * mesh.positions[idx[0]] + b.x * mesh.positions[idx[1]] + b.y * mesh.positions[idx[2]];
        const Vec3 ng = mesh.face_normal(t);
        Vec3 ns = ng;
        if (!mesh.normals.empty()) {
          const Vec3 m = b0 * mesh.normals[idx[0]] + b.x * mesh.normals[idx[1]] + b.y * mesh.normals[idx[2]];
          if (glm::length(m) > 0.0f) ns = glm::normalize(m);
          if (glm::dot(ns, ng) < 0.0f) ns = -ns;
        }
        sum += Vec3d(both_faces(scene, lights, p, ns, ng, *scene.bsdfs[surface.bsdf_of(unsigned(t))]));
      }
    }
    integral += areas[s] * (sum / double(n));
  }
  return Rgb(integral / total_area);
}

}  // namespace radiant
