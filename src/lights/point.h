// Isotropic point light of intensity I (W/sr). With the default
// inverse-square falloff it gives irradiance I cos(theta) / r^2; with
// "falloff": "none" (the lecture's option) I cos(theta).
#pragma once

#include <radiant/light.h>

namespace radiant {

class ParamSet;

class PointLight final : public Light {
 public:
  PointLight(Vec3 position, Rgb intensity, bool inverse_square)
      : m_position(position), m_intensity(intensity), m_inverse_square(inverse_square) {}
  static std::unique_ptr<Light> create(const ParamSet& params);

  std::optional<LightSample> sample_li(const ShadingPoint& sp, Vec2 u, LightStrategy strategy) const override;
  void sample_li_batch(const ReceiverPoints& points, Vec2 u, LightStrategy strategy,
                       std::span<LightSample> out) const override;
  float pdf_li(const ShadingPoint&, Vec3, const LightHit&, LightStrategy) const override { return 0.0f; }
  bool is_delta() const override { return true; }
  float power() const override { return 4.0f * kPi * luminance(m_intensity); }
  std::string name() const override { return "point"; }

  Vec3 position() const { return m_position; }
  Rgb intensity() const { return m_intensity; }
  bool inverse_square() const { return m_inverse_square; }

 private:
  // What sample_li returns at p (li = 0 for nothing), shared with the batch.
  LightSample sample_at(Vec3 p) const;
  Vec3 m_position;
  Rgb m_intensity;
  bool m_inverse_square;
};

// Reads the falloff field shared by point and spot lights.
bool read_inverse_square_falloff(const ParamSet& params);

}  // namespace radiant
