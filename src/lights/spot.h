// Spot light: a point light of intensity I (W/sr) on its axis, scaled by
// smoothstep(cos(cone_angle), cos(falloff_start), cos(angle to the axis)):
// full inside falloff_start, zero outside cone_angle.
#pragma once

#include <radiant/light.h>

namespace radiant {

class ParamSet;

class SpotLight final : public Light {
 public:
  SpotLight(Vec3 position, Vec3 direction, Rgb intensity, float cone_angle_deg, float falloff_start_deg,
            bool inverse_square);
  static std::unique_ptr<Light> create(const ParamSet& params);

  std::optional<LightSample> sample_li(const ShadingPoint& sp, Vec2 u, LightStrategy strategy) const override;
  void sample_li_batch(const ReceiverPoints& points, Vec2 u, LightStrategy strategy,
                       std::span<LightSample> out) const override;
  float pdf_li(const ShadingPoint&, Vec3, const LightHit&, LightStrategy) const override { return 0.0f; }
  bool is_delta() const override { return true; }
  // 2 pi I [(1 - cos_inner) + (cos_inner - cos_outer) / 2] (CLOSED_FORMS.md).
  float power() const override;
  std::string name() const override { return "spot"; }

  // The angular scale factor in [0, 1] for a direction leaving the light.
  float falloff(Vec3 w_from_light) const;
  Vec3 position() const { return m_position; }
  Rgb intensity() const { return m_intensity; }
  bool inverse_square() const { return m_inverse_square; }

 private:
  // What sample_li returns at p (li = 0 for nothing), shared with the batch.
  LightSample sample_at(Vec3 p) const;
  Vec3 m_position, m_direction;
  Rgb m_intensity;
  float m_cos_outer, m_cos_inner;
  bool m_inverse_square;
};

}  // namespace radiant
