// Spherical area light: a sphere of radius r (m) emitting uniform radiance L
// (W/(m^2 sr)) outwards. Given "intensity" I (W/sr) instead, L = I / (pi r^2),
// so a shrinking sphere keeps the look of a point light of intensity I.
// Strategies (densities per unit solid angle at the receiver):
//  - Best: uniform over the cone of directions the sphere subtends, pdf
//    1 / (2 pi (1 - cos theta_max)), with 1 - cos theta_max computed as
//    sin^2 / (1 + cos) so that spheres far smaller than their distance keep
//    their precision;
//  - Area: uniform over the cap of the sphere visible from the receiver,
//    pdf_area 1 / (2 pi r^2 (1 - r/d)), converted to solid angle by
//    dist^2 / cos(theta_light).
// A receiver inside or on the sphere gets no light.
#pragma once

#include <radiant/light.h>

namespace radiant {

class ParamSet;
class SceneBuilder;

class SphereLight final : public Light {
 public:
  SphereLight(Vec3 center, float radius, Rgb radiance);
  // Reads center, radius and radiance (or intensity); adds the sphere's
  // visible surface through the builder.
  static std::unique_ptr<Light> create(const ParamSet& params, SceneBuilder& builder);

  std::optional<LightSample> sample_li(const ShadingPoint& sp, Vec2 u, LightStrategy strategy) const override;
  float pdf_li(const ShadingPoint& sp, Vec3 wi, const LightHit& hit, LightStrategy strategy) const override;
  // L on the outside of the sphere, 0 seen from inside.
  Rgb le(Vec3 wi, const LightHit& hit) const override;
  bool is_delta() const override { return false; }
  bool can_occlude_own_samples() const override { return true; }
  // pi * area * luminance(L) = 4 pi^2 r^2 luminance(L).
  float power() const override;
  std::string name() const override { return "sphere"; }
  // An isotropic point light of intensity L pi r^2 at the centre, shadow
  // rays ending on the sphere (stand_in.h).
  StandIn stand_in() const override;

  Vec3 center() const { return m_center; }
  float radius() const { return m_radius; }
  Rgb radiance() const { return m_radiance; }

 private:
  // The cone the sphere subtends from p: false when p is inside or on it.
  struct Cone {
    Vec3 axis;          // unit, from p towards the centre
    float dist;         // |centre - p|
    float sin2_max;     // sin^2(theta_max) = r^2 / dist^2
    float one_minus_cos;
  };
  bool cone_from(Vec3 p, Cone* cone) const;
  std::optional<LightSample> sample_cone(const ShadingPoint& sp, Vec2 u) const;
  std::optional<LightSample> sample_cap(const ShadingPoint& sp, Vec2 u) const;
  float cap_pdf_area(const Cone& cone) const;

  Vec3 m_center;
  float m_radius;
  Rgb m_radiance;
};

}  // namespace radiant
