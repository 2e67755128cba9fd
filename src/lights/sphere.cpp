#include "lights/sphere.h"

#include <radiant/sampling.h>
#include <radiant/params.h>

#include <radiant/scene_builder.h>
#include "lights/stand_in.h"

namespace radiant {

SphereLight::SphereLight(Vec3 center, float radius, Rgb radiance)
    : m_center(center), m_radius(radius), m_radiance(radiance) {}

std::unique_ptr<Light> SphereLight::create(const ParamSet& params, SceneBuilder& builder) {
  const Vec3 center = params.get_vec3("center");
  const float radius = params.get_positive("radius", 1.0f);
  Rgb radiance(1.0f);
  if (params.has("intensity")) {
    if (params.has("radiance")) params.fail("intensity", "give either radiance or intensity, not both");
    // A uniform sphere of radiance L has intensity pi r^2 L in every direction.
    radiance = params.get_rgb("intensity") / (kPi * radius * radius);
    if (!is_finite(radiance)) params.fail("radius", "too small for the given intensity");
  } else {
    radiance = params.get_rgb("radiance", Rgb(1.0f));
  }
  builder.add_sphere(center, radius, -1, builder.next_light_index());
  return std::make_unique<SphereLight>(center, radius, radiance);
}

float SphereLight::power() const { return 4.0f * kPi * kPi * m_radius * m_radius * luminance(m_radiance); }

bool SphereLight::cone_from(Vec3 p, Cone* cone) const {
  const Vec3 d = m_center - p;
  const float dist2 = glm::dot(d, d);
  if (!(dist2 > m_radius * m_radius)) return false;  // inside or on the sphere
  cone->dist = std::sqrt(dist2);
  cone->axis = d / cone->dist;
  cone->sin2_max = std::min(1.0f, m_radius * m_radius / dist2);
  // 1 - cos = sin^2 / (1 + cos): no cancellation for tiny cones.
  const float cos_max = safe_sqrt(1.0f - cone->sin2_max);
  cone->one_minus_cos = cone->sin2_max / (1.0f + cos_max);
  return cone->one_minus_cos > 0.0f;
}

float SphereLight::cap_pdf_area(const Cone& cone) const {
  // The visible cap: points whose angle gamma from the axis towards the
  // receiver has cos(gamma) >= r / d; its area is 2 pi r^2 (1 - r / d).
  return 1.0f / (kTwoPi * m_radius * m_radius * (1.0f - m_radius / cone.dist));
}

std::optional<LightSample> SphereLight::sample_li(const ShadingPoint& sp, Vec2 u, LightStrategy strategy) const {
  return strategy == LightStrategy::Area ? sample_cap(sp, u) : sample_cone(sp, u);
}

std::optional<LightSample> SphereLight::sample_cone(const ShadingPoint& sp, Vec2 u) const {
  Cone cone;
  if (!cone_from(sp.p, &cone)) return std::nullopt;
  // A direction in the cone, then the near intersection with the sphere:
  // t = d cos(theta) - sqrt(r^2 - d^2 sin^2(theta)).
  const Vec3 local = square_to_uniform_cone(u, cone.one_minus_cos);
  const float sin2 = std::min(local.x * local.x + local.y * local.y, cone.sin2_max);
  const float t = cone.dist * local.z - cone.dist * safe_sqrt(cone.sin2_max - sin2);
  const Frame frame = Frame::from_normal(cone.axis);
  LightSample s;
  s.wi = glm::normalize(frame.to_world(local));
  s.dist = std::max(t, 0.0f);
  s.li = m_radiance;
  s.pdf = uniform_cone_pdf(cone.one_minus_cos);
  return s;
}

std::optional<LightSample> SphereLight::sample_cap(const ShadingPoint& sp, Vec2 u) const {
  Cone cone;
  if (!cone_from(sp.p, &cone)) return std::nullopt;
  // A point uniform in area on the visible cap (uniform in cos(gamma) over
  // [r / d, 1] and in azimuth about the axis towards the receiver).
  const float cos_lo = m_radius / cone.dist;
  const float cos_g = 1.0f - u.x * (1.0f - cos_lo);
  const float sin_g = safe_sqrt(1.0f - cos_g * cos_g);
  const float phi = kTwoPi * u.y;
  const Frame frame = Frame::from_normal(-cone.axis);
  const Vec3 n = frame.to_world(Vec3(sin_g * std::cos(phi), sin_g * std::sin(phi), cos_g));
  // Nothing on the rim, where the receiver sees the sphere edge-on.
  return sample_from_area(sp, m_center + m_radius * n, n, m_radiance, cap_pdf_area(cone));
}

float SphereLight::pdf_li(const ShadingPoint& sp, Vec3 wi, const LightHit& hit, LightStrategy strategy) const {
  Cone cone;
  if (!cone_from(sp.p, &cone)) return 0.0f;
  if (strategy == LightStrategy::Area) {
    const float cos_light = -glm::dot(hit.n, wi);
    if (!(cos_light > 0.0f)) return 0.0f;
    return cap_pdf_area(cone) * hit.dist * hit.dist / cos_light;
  }
  return uniform_cone_pdf(cone.one_minus_cos);
}

Rgb SphereLight::le(Vec3 wi, const LightHit& hit) const {
  return glm::dot(hit.n, wi) < 0.0f ? m_radiance : Rgb(0.0f);
}

StandIn SphereLight::stand_in() const {
  StandIn s;
  s.lights.push_back(
      std::make_unique<StandInPointLight>(m_center, m_radiance * (kPi * m_radius * m_radius), std::vector<StandInPointLight::Face>{}, m_radius));
  s.description = "sphere -> isotropic point light at its centre, intensity L pi r^2";
  return s;
}

}  // namespace radiant
