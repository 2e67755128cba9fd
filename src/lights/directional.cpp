#include "lights/directional.h"

#include <radiant/params.h>

namespace radiant {

std::unique_ptr<Light> DirectionalLight::create(const ParamSet& params) {
  const Vec3 direction = params.get_direction("direction");
  const Rgb irradiance = params.get_rgb("irradiance", Rgb(1.0f));
  return std::make_unique<DirectionalLight>(direction, irradiance);
}

std::optional<LightSample> DirectionalLight::sample_li(const ShadingPoint&, Vec2, LightStrategy) const {
  LightSample s;
  s.wi = -m_direction;
  s.li = m_irradiance;
  s.pdf = 1.0f;
  s.dist = kInfinity;
  s.delta = true;
  return s;
}

}  // namespace radiant
