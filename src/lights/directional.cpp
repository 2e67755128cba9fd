#include "lights/directional.h"

#include <radiant/params.h>

namespace radiant {

std::unique_ptr<Light> DirectionalLight::create(const ParamSet& params) {
  const Vec3 direction = params.get_direction("direction");
  const Rgb irradiance = params.get_rgb("irradiance", Rgb(1.0f));
  return std::make_unique<DirectionalLight>(direction, irradiance);
}

inline LightSample DirectionalLight::sample_at(Vec3) const {
  LightSample s;
  s.wi = -m_direction;
  s.li = m_irradiance;
  s.pdf = 1.0f;
  s.dist = kInfinity;
  s.delta = true;
  return s;
}

std::optional<LightSample> DirectionalLight::sample_li(const ShadingPoint& sp, Vec2, LightStrategy) const {
  return sample_at(sp.p);
}

void DirectionalLight::sample_li_batch(const ReceiverPoints& points, Vec2, LightStrategy,
                                       std::span<LightSample> out) const {
  for (size_t i = 0; i < points.size(); ++i) out[i] = sample_at(points.p(i));
}

}  // namespace radiant
