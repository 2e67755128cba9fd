// Environment light: radiance L(d) (W/(m^2 sr)) arriving from infinitely far
// away along every direction d. Either a constant `radiance`, or a
// latitude-longitude map `file` (any format OpenImageIO reads) times
// `scale`, looked up per texel (nearest, no interpolation) with SPEC.md's
// mapping: u = atan2(d.x, -d.z) / (2 pi) wrapped into [0, 1),
// v = acos(d.y) / pi, (u, v) = (0, 0) the top-left corner of the image.
// Strategies (densities per unit solid angle):
//  - Best, map: importance sampling of a piecewise-constant 2D distribution
//    of texel luminance times the texel row's mean sin(theta); a direction's
//    density is pdf_uv / (2 pi^2 sin(theta)).
//  - Best, constant: cosine-weighted about the shading normal, pdf
//    max(0, cos) / pi (the BSDFs are zero below the shading horizon, so no
//    light is missed).
//  - Area (an environment has no area): uniform over the sphere, 1 / (4 pi).
#pragma once

#include <radiant/light.h>
#include <radiant/sampling.h>

#include "lights/environment_sh.h"

#include <vector>

namespace radiant {

class SceneBuilder;

class ParamSet;

class EnvironmentLight final : public Light {
 public:
  // A constant environment.
  explicit EnvironmentLight(Rgb radiance);
  // A latitude-longitude map, texels row-major with row 0 at the top (+y),
  // already scaled; every texel finite and >= 0.
  EnvironmentLight(int width, int height, std::vector<Rgb> texels);
  // Reads radiance, or file and scale.
  static std::unique_ptr<Light> create(const ParamSet& params, SceneBuilder& builder);

  std::optional<LightSample> sample_li(const ShadingPoint& sp, Vec2 u, LightStrategy strategy) const override;
  float pdf_li(const ShadingPoint& sp, Vec3 wi, const LightHit& hit, LightStrategy strategy) const override;
  // L(wi): the radiance arriving along -wi, from the direction wi.
  Rgb le(Vec3 wi, const LightHit&) const override { return radiance(wi); }
  bool is_delta() const override { return false; }
  bool is_environment() const override { return true; }
  // pi R^2 times the mean luminance over the sphere, R the scene's bounding
  // radius (the power crossing the scene's bounding disk).
  float power() const override;
  std::string name() const override { return "environment"; }
  // A constant environment: its radiance in the ambient term. A map: up to
  // kMaxSuns directional lights for its bright texels (luminance at least
  // kBrightRatio times the map's mean), texels within kSunAngle degrees of a
  // light's direction grouped into it, each with the exact irradiance its
  // texels give a receiver that sees them all above its horizon; the mean
  // radiance of the other texels in the ambient term (docs/shading_modes.md).
  StandIn stand_in() const override;
  static constexpr int kMaxSuns = 4;
  static constexpr float kBrightRatio = 32.0f;
  static constexpr float kSunAngle = 10.0f;
  void set_scene_bounds(Vec3, float radius) override { m_scene_radius = radius; }

  bool is_constant() const { return m_texels.empty(); }
  // The constant radiance (meaningful when is_constant()).
  Rgb constant_radiance() const { return m_constant; }
  // Radiance seen looking along the unit direction w.
  Rgb radiance(Vec3 w) const;
  int width() const { return m_width; }
  int height() const { return m_height; }
  // The mean radiance over the sphere of directions.
  Rgb mean_radiance() const { return m_mean; }

  // A map's stand-in for the control variate of diffuse receivers
  // (environment_sh.h: its order-2 spherical-harmonics projection, bright
  // texels apart), computed once at construction; null for a constant
  // environment.
  const EnvironmentControl* control() const { return m_control_usable ? &m_control : nullptr; }
  // The row-major index of the texel the unit direction w falls in.
  size_t texel_index(Vec3 w) const;

  // SPEC.md's mapping and its inverse.
  static Vec2 direction_to_uv(Vec3 w);
  static Vec3 uv_to_direction(Vec2 uv);

 private:
  Rgb texel(Vec2 uv) const;
  size_t texel_index(Vec2 uv) const;

  Rgb m_constant{0.0f};
  int m_width = 0, m_height = 0;
  std::vector<Rgb> m_texels;  // empty for a constant environment
  Distribution2D m_distribution;
  Rgb m_mean{0.0f};
  EnvironmentControl m_control;
  bool m_control_usable = false;
  float m_scene_radius = 1.0f;
};

}  // namespace radiant
