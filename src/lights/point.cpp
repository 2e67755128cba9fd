#include "lights/point.h"

#include <radiant/params.h>

namespace radiant {

bool read_inverse_square_falloff(const ParamSet& params) {
  const std::string falloff = params.get_string("falloff", "inverse_square");
  if (falloff == "inverse_square") return true;
  if (falloff == "none") return false;
  params.fail("falloff", "expected \"inverse_square\" or \"none\", got \"" + falloff + "\"");
}

std::unique_ptr<Light> PointLight::create(const ParamSet& params) {
  const Vec3 position = params.get_vec3("position");
  const Rgb intensity = params.get_rgb("intensity", Rgb(1.0f));
  const bool inverse_square = read_inverse_square_falloff(params);
  return std::make_unique<PointLight>(position, intensity, inverse_square);
}

// A point at the light itself receives nothing (li = 0).
inline LightSample PointLight::sample_at(Vec3 p) const {
  LightSample s;
  const Vec3 d = m_position - p;
  const float r2 = glm::dot(d, d);
  if (!(r2 > 0.0f)) return s;
  const float r = std::sqrt(r2);
  s.wi = d / r;
  s.li = m_inverse_square ? m_intensity / r2 : m_intensity;
  s.pdf = 1.0f;
  s.dist = r;
  s.delta = true;
  return s;
}

std::optional<LightSample> PointLight::sample_li(const ShadingPoint& sp, Vec2, LightStrategy) const {
  const LightSample s = sample_at(sp.p);
  if (!(s.pdf > 0.0f)) return std::nullopt;
  return s;
}

void PointLight::sample_li_batch(std::span<const ShadingPoint> points, Vec2, LightStrategy,
                                 std::span<LightSample> out) const {
  for (size_t i = 0; i < points.size(); ++i) out[i] = sample_at(points[i].p);
}

}  // namespace radiant
