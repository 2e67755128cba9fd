// Directional light: irradiance E (W/m^2) on a surface facing it, arriving
// from infinitely far along `direction` (the direction the light travels).
#pragma once

#include <radiant/light.h>

namespace radiant {

class ParamSet;

class DirectionalLight final : public Light {
 public:
  DirectionalLight(Vec3 direction, Rgb irradiance) : m_direction(glm::normalize(direction)), m_irradiance(irradiance) {}
  static std::unique_ptr<Light> create(const ParamSet& params);

  std::optional<LightSample> sample_li(const ShadingPoint& sp, Vec2 u, LightStrategy strategy) const override;
  void sample_li_batch(const ReceiverPoints& points, Vec2 u, LightStrategy strategy,
                       std::span<LightSample> out) const override;
  float pdf_li(const ShadingPoint&, Vec3, const LightHit&, LightStrategy) const override { return 0.0f; }
  bool is_delta() const override { return true; }
  // E times the scene's cross-section pi R^2.
  float power() const override { return kPi * sqr(m_scene_radius) * luminance(m_irradiance); }
  std::string name() const override { return "directional"; }
  void set_scene_bounds(Vec3, float radius) override { m_scene_radius = radius; }

  Vec3 direction() const { return m_direction; }
  Rgb irradiance() const { return m_irradiance; }

 private:
  // What sample_li returns at p (li = 0 for nothing), shared with the batch.
  LightSample sample_at(Vec3 p) const;
  Vec3 m_direction;
  Rgb m_irradiance;
  float m_scene_radius = 1.0f;
};

}  // namespace radiant
