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

std::optional<LightSample> PointLight::sample_li(const ShadingPoint& sp, Vec2, LightStrategy) const {
  const Vec3 d = m_position - sp.p;
  const float r2 = glm::dot(d, d);
  if (!(r2 > 0.0f)) return std::nullopt;
  const float r = std::sqrt(r2);
  LightSample s;
  s.wi = d / r;
  s.li = m_inverse_square ? m_intensity / r2 : m_intensity;
  s.pdf = 1.0f;
  s.dist = r;
  s.delta = true;
  return s;
}

}  // namespace radiant
