// AnalyticIntegrator: dispatches each light and material to its closed form
// (analytic_polygon.cpp). Lights and BSDFs are recognised by their concrete
// types.
#include "integrators/analytic.h"

#include <radiant/error.h>

#include "bsdfs/lambert.h"

#include <cmath>
#include <numbers>
#include <set>

#include "lights/sphere.h"
#include "lights/quad.h"
#include "lights/mesh.h"
#include "lights/environment.h"
#include "bsdfs/phong.h"

namespace radiant {

namespace {

using analytic::Vec3d;

enum class LightKind { Delta, Sphere, Polygon, ConstantEnvironment, Unsupported };
enum class MaterialKind { Lambert, Phong, Unsupported };

LightKind light_kind(const Light& light) {
  if (light.is_delta()) return LightKind::Delta;
  if (dynamic_cast<const SphereLight*>(&light)) return LightKind::Sphere;
  if (dynamic_cast<const QuadLight*>(&light)) return LightKind::Polygon;
  if (dynamic_cast<const MeshLight*>(&light)) return LightKind::Polygon;
  if (const auto* env = dynamic_cast<const EnvironmentLight*>(&light)) {
    return env->is_constant() ? LightKind::ConstantEnvironment : LightKind::Unsupported;
  }
  return LightKind::Unsupported;
}

MaterialKind material_kind(const Bsdf& bsdf) {
  if (dynamic_cast<const Lambert*>(&bsdf)) return MaterialKind::Lambert;
  if (const auto* p = dynamic_cast<const Phong*>(&bsdf)) {
    const float e = p->exponent();
    return (e >= 0.0f && e <= float(analytic::kMaxExponent) && e == std::floor(e)) ? MaterialKind::Phong
                                                                                     : MaterialKind::Unsupported;
  }
  return MaterialKind::Unsupported;
}

Vec3d to_d(Vec3 v) { return Vec3d(v); }

// Whether some vertex lies below the plane through the receiver with this
// normal (so that clipping against it changes the polygon).
bool crosses_below(const analytic::Polygon& poly, Vec3d normal) {
  for (const Vec3d& v : poly.vertices())
    if (glm::dot(normal, v) < 0.0) return true;
  return false;
}

// The reflected radiance from one uniform polygon of radiance L (vertices
// relative to the receiver) for the material at the receiver: n the shading
// normal, ng the geometric one, wo the view direction (world, unit). Clips
// only against the planes the polygon crosses.
Rgb polygon_reflection(analytic::Polygon poly, Rgb L, const Bsdf& bsdf, const Phong* phong_or_null, Vec3d n, Vec3d ng,
                       Vec3d wo) {
  if (crosses_below(poly, n)) poly = analytic::clip_polygon(poly, n);
  if (glm::dot(n, ng) < 1.0 - 1e-9 && crosses_below(poly, ng)) poly = analytic::clip_polygon(poly, ng);
  if (poly.n < 3) return Rgb(0.0f);
  const double irradiance = analytic::clipped_polygon_irradiance(poly, n);  // per unit radiance
  if (!phong_or_null) return float(irradiance * std::numbers::inv_pi) * bsdf.diffuse_albedo() * L;
  const Phong& phong = *phong_or_null;
  const int p = int(phong.exponent());
  Rgb out = float(irradiance * std::numbers::inv_pi) * phong.diffuse() * L;
  // The lobe is about the mirror direction of the view; clip to its half-space.
  const Vec3d r = 2.0 * glm::dot(n, wo) * n - wo;
  const analytic::Polygon lobe = crosses_below(poly, r) ? analytic::clip_polygon(poly, r) : poly;
  if (lobe.n < 3) return out;
  double spec = 0.0;
  switch (phong.variant()) {
    case PhongVariant::Classic: spec = analytic::axial_moment(lobe, r, p); break;
    case PhongVariant::Modified: spec = analytic::double_axis_moment(lobe, r, n, p); break;
    case PhongVariant::Normalized:
      spec = (p + 2.0) / (2.0 * std::numbers::pi) * analytic::double_axis_moment(lobe, r, n, p);
      break;
  }
  out += float(spec) * phong.specular() * L;
  return out;
}

// The reflected radiance under a constant environment of radiance L.
Rgb environment_reflection(Rgb L, const Bsdf& bsdf, const Phong* phong_or_null, double cos_view) {
  if (!phong_or_null) return bsdf.diffuse_albedo() * L;
  const Phong& phong = *phong_or_null;
  const int p = int(phong.exponent());
  double spec = 0.0;
  const double a = analytic::normalized_phong_albedo(cos_view, p);
  switch (phong.variant()) {
    case PhongVariant::Classic: spec = analytic::lune_moment(cos_view, p); break;
    case PhongVariant::Modified: spec = 2.0 * std::numbers::pi / (p + 2.0) * a; break;
    case PhongVariant::Normalized: spec = a; break;
  }
  return (phong.diffuse() + float(spec) * phong.specular()) * L;
}

}  // namespace

AnalyticIntegrator::AnalyticIntegrator(const Scene& scene, const RenderOptions& options) : m_scene(scene) {
  // The materials the surfaces actually use.
  std::set<int> used;
  for (const Surface& s : scene.surfaces)
    for (int b : s.face_bsdf)
      if (b >= 0) used.insert(b);
  const auto material_name = [&](int b) {
    return (size_t(b) < scene.bsdf_names.size() ? "material \"" + scene.bsdf_names[b] + "\" (" : "material (") +
           scene.bsdfs[b]->name() + ")";
  };
  for (size_t k = 0; k < scene.lights.size(); ++k) {
    const Light& light = *scene.lights[k];
    const LightKind kind = light_kind(light);
    const std::string light_name = "lights[" + std::to_string(k) + "] (" + light.name() + ")";
    if (kind == LightKind::Delta) continue;
    if (kind == LightKind::Unsupported) {
      throw InputError(scene.source + ": --estimator analytic: " + light_name + " has no closed form" +
                       (light.is_environment() ? " (only constant environments do)" : ""));
    }
    for (int b : used) {
      if (!has_closed_form(light, *scene.bsdfs[b])) {
        throw InputError(scene.source + ": --estimator analytic: " + material_name(b) + " under " + light_name +
                         " has no closed form (supported: Lambert under sphere, quad, mesh and constant environment "
                         "lights; Phong with an integer exponent up to 2^20 under quad, mesh and constant environment "
                         "lights)");
      }
    }
  }
}

Rgb AnalyticIntegrator::li(const Ray& ray, const std::optional<SurfaceHit>& hit, Sampler&) const {
  if (!hit || !hit->bsdf) return emitted_radiance(m_scene, ray, hit);
  return reflected(*hit, -ray.d);
}

Rgb AnalyticIntegrator::reflected(const SurfaceHit& hit, Vec3 wo_world) const {
  const Frame frame = Frame::from_normal_tangent(hit.ns, hit.dpdu);
  Rgb sum = delta_lights_radiance(m_scene, hit.shading_point(), frame, wo_world, *hit.bsdf, /*shadows=*/false);
  for (const auto& light : m_scene.lights) {
    if (!light->is_delta() && has_closed_form(*light, *hit.bsdf)) sum += unshadowed_reflection(*light, hit, wo_world);
  }
  return sum;
}

bool has_closed_form(const Light& light, const Bsdf& bsdf) {
  const LightKind kind = light_kind(light);
  const MaterialKind m = material_kind(bsdf);
  if (kind == LightKind::Unsupported || kind == LightKind::Delta || m == MaterialKind::Unsupported) return false;
  return m == MaterialKind::Lambert || kind != LightKind::Sphere;
}

bool closed_form_matches_sampling(const Light& light, const SurfaceHit& hit) {
  // Normals that differ by round-off only (a flat mesh's interpolated vertex
  // normals) count as equal, as in polygon_reflection: the sliver between
  // the two hemispheres then weighs less than 1e-9 of the integral.
  if (hit.ns == hit.ng || glm::dot(glm::normalize(Vec3d(hit.ns)), glm::normalize(Vec3d(hit.ng))) >= 1.0 - 1e-9)
    return true;
  switch (light_kind(light)) {
    case LightKind::Polygon: return true;  // clipped to both tangent planes
    case LightKind::Sphere: {
      // Snyder's formula knows only ns's horizon: exact when the whole
      // sphere lies above ng's tangent plane as well.
      const auto& s = dynamic_cast<const SphereLight&>(light);
      return glm::dot(hit.ng, s.center() - hit.p) > s.radius() * (1.0f + 1e-4f);
    }
    default: return false;  // the environment's hemisphere is ns's alone
  }
}

Rgb unshadowed_reflection(const Light& light, const SurfaceHit& hit, Vec3 wo_world) {
  return ClosedForm(light, *hit.bsdf).unshadowed(hit, wo_world);
}

ClosedForm::ClosedForm(const Light& light, const Bsdf& bsdf) : m_light(&light), m_bsdf(&bsdf) {
  if (!has_closed_form(light, bsdf)) return;
  if (material_kind(bsdf) == MaterialKind::Phong) m_phong = &static_cast<const Phong&>(bsdf);
  if (dynamic_cast<const SphereLight*>(&light)) m_kind = Kind::Sphere;
  else if (dynamic_cast<const QuadLight*>(&light)) m_kind = Kind::Quad;
  else if (dynamic_cast<const MeshLight*>(&light)) m_kind = Kind::Mesh;
  else m_kind = Kind::ConstantEnvironment;  // the only other light kind with a closed form
}

Rgb ClosedForm::unshadowed(const SurfaceHit& hit, Vec3 wo_world) const {
  const double cos_view = glm::dot(hit.ns, wo_world);
  if (!(cos_view > 0.0)) return Rgb(0.0f);
  const Vec3d x = to_d(hit.p), n = glm::normalize(to_d(hit.ns)), ng = glm::normalize(to_d(hit.ng)),
              wo = glm::normalize(to_d(wo_world));
  const Bsdf& bsdf = *m_bsdf;
  switch (m_kind) {
    case Kind::None: return Rgb(0.0f);
    case Kind::Sphere: {
      const auto& s = static_cast<const SphereLight&>(*m_light);
      const Vec3d to_c = to_d(s.center()) - x;
      const double d = glm::length(to_c), R = double(s.radius());
      if (!(d > R)) return Rgb(0.0f);
      const double e = analytic::sphere_irradiance(R / d, glm::dot(n, to_c) / d);
      return float(e * std::numbers::inv_pi) * bsdf.diffuse_albedo() * Rgb(s.radiance());
    }
    case Kind::Quad: {
      const auto& q = static_cast<const QuadLight&>(*m_light);
      const Vec3d c = to_d(q.corner()) - x, eu = to_d(q.edge_u()), ev = to_d(q.edge_v());
      // One-sided: only the side its normal faces is lit.
      if (!(glm::dot(-c, to_d(q.normal())) > 0.0)) return Rgb(0.0f);
      return polygon_reflection({c, c + eu, c + eu + ev, c + ev}, Rgb(q.radiance()), bsdf, m_phong, n, ng, wo);
    }
    case Kind::Mesh: {
      Rgb sum(0.0f);
      const auto& ml = static_cast<const MeshLight&>(*m_light);
      const TriangleMesh& mesh = ml.mesh();
      for (size_t i = 0; i < mesh.triangle_count(); ++i) {
        const Vec3d a = to_d(mesh.vertex(i, 0)) - x, b = to_d(mesh.vertex(i, 1)) - x, c = to_d(mesh.vertex(i, 2)) - x;
        if (!(glm::dot(-a, glm::cross(b - a, c - a)) > 0.0)) continue;
        sum += polygon_reflection({a, b, c}, Rgb(ml.triangle_radiance(int(i))), bsdf, m_phong, n, ng, wo);
      }
      return sum;
    }
    case Kind::ConstantEnvironment: {
      const auto& env = static_cast<const EnvironmentLight&>(*m_light);
      return environment_reflection(Rgb(env.constant_radiance()), bsdf, m_phong, cos_view);
    }
  }
  return Rgb(0.0f);
}

}  // namespace radiant
