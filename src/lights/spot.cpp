#include "lights/spot.h"

#include "lights/point.h"

#include <radiant/params.h>

namespace radiant {

SpotLight::SpotLight(Vec3 position, Vec3 direction, Rgb intensity, float cone_angle_deg, float falloff_start_deg,
                     bool inverse_square)
    : m_position(position),
      m_direction(glm::normalize(direction)),
      m_intensity(intensity),
      m_cos_outer(std::cos(radians(cone_angle_deg))),
      m_cos_inner(std::cos(radians(falloff_start_deg))),
      m_inverse_square(inverse_square) {}

std::unique_ptr<Light> SpotLight::create(const ParamSet& params) {
  const Vec3 position = params.get_vec3("position");
  const Vec3 direction = params.get_direction("direction");
  const Rgb intensity = params.get_rgb("intensity", Rgb(1.0f));
  const float cone = params.get_positive("cone_angle", 30.0f);
  if (cone > 180.0f) params.fail("cone_angle", "must not exceed 180 degrees");
  const float start = params.get_non_negative("falloff_start", cone);
  if (start > cone) params.fail("falloff_start", "must not exceed cone_angle");
  const bool inverse_square = read_inverse_square_falloff(params);
  return std::make_unique<SpotLight>(position, direction, intensity, cone, start, inverse_square);
}

float SpotLight::falloff(Vec3 w) const {
  const float c = glm::dot(w, m_direction);
  if (c >= m_cos_inner) return 1.0f;
  if (c <= m_cos_outer) return 0.0f;
  const float t = (c - m_cos_outer) / (m_cos_inner - m_cos_outer);
  return t * t * (3.0f - 2.0f * t);
}

float SpotLight::power() const {
  return kTwoPi * luminance(m_intensity) * ((1.0f - m_cos_inner) + 0.5f * (m_cos_inner - m_cos_outer));
}

// A point at the light itself receives nothing (li = 0).
inline LightSample SpotLight::sample_at(Vec3 p) const {
  LightSample s;
  const Vec3 d = m_position - p;
  const float r2 = glm::dot(d, d);
  if (!(r2 > 0.0f)) return s;
  const float r = std::sqrt(r2);
  s.wi = d / r;
  const Rgb i = m_intensity * falloff(-s.wi);
  s.li = m_inverse_square ? i / r2 : i;
  s.pdf = 1.0f;
  s.dist = r;
  s.delta = true;
  return s;
}

std::optional<LightSample> SpotLight::sample_li(const ShadingPoint& sp, Vec2, LightStrategy) const {
  const LightSample s = sample_at(sp.p);
  if (!(s.pdf > 0.0f)) return std::nullopt;
  return s;
}

void SpotLight::sample_li_batch(const ReceiverPoints& points, Vec2, LightStrategy,
                                std::span<LightSample> out) const {
  for (size_t i = 0; i < points.size(); ++i) out[i] = sample_at(points.p(i));
}

}  // namespace radiant
