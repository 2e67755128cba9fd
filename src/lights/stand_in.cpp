#include "lights/stand_in.h"

namespace radiant {

StandInPointLight::StandInPointLight(Vec3 position, Rgb isotropic, std::vector<Face> faces, float clearance)
    : m_position(position), m_isotropic(isotropic), m_faces(std::move(faces)), m_clearance(clearance) {}

Rgb StandInPointLight::intensity(Vec3 w) const {
  Rgb sum = m_isotropic;
  for (const Face& f : m_faces) sum += f.radiance_area * std::max(0.0f, glm::dot(f.n, w));
  return sum;
}

std::optional<LightSample> StandInPointLight::sample_li(const ShadingPoint& sp, Vec2, LightStrategy) const {
  const Vec3 d = m_position - sp.p;
  const float dist = glm::length(d);
  // Nothing reaches a receiver inside the sphere a stand-in replaces.
  if (!(dist > m_clearance)) return std::nullopt;
  LightSample s;
  s.wi = d / dist;
  s.li = intensity(-s.wi) / (dist * dist);
  s.pdf = 1.0f;
  s.dist = dist - m_clearance;
  s.delta = true;
  if (!is_finite(s.li)) return std::nullopt;
  return s;
}

float StandInPointLight::power() const {
  float sum = 4.0f * kPi * luminance(m_isotropic);
  for (const Face& f : m_faces) sum += kPi * luminance(f.radiance_area);
  return sum;
}

}  // namespace radiant
