// Parallelogram area light corner + s edge_u + t edge_v (s, t in [0, 1])
// emitting uniform radiance L (W/(m^2 sr)) on the side of its geometric
// normal normalize(edge_u x edge_v) only.
// Strategies (densities per unit solid angle at the receiver):
//  - Best: uniform over the solid angle the quad subtends, pdf 1 / Omega.
//    A rectangle uses the spherical-rectangle warp (Urena, Fajardo and King
//    2013) in float from a frame cached per light (SphericalRectangleF,
//    spherical.h; double where float is not accurate); a parallelogram that is not a rectangle is split into two
//    spherical triangles (Arvo 1995) chosen in proportion to their solid
//    angles. Where Omega < kMinSphericalSolidAngle (spherical.h) the warps
//    lose their accuracy and Best falls back to area sampling.
//  - Area: uniform over the quad's area, pdf_area 1 / A converted to solid
//    angle by dist^2 / cos(theta_light).
#pragma once

#include <radiant/light.h>
#include <radiant/spherical.h>

namespace radiant {

class ParamSet;
class SceneBuilder;

class QuadLight final : public Light {
 public:
  QuadLight(Vec3 corner, Vec3 edge_u, Vec3 edge_v, Rgb radiance);
  // Reads corner, edge_u, edge_v and radiance; adds the quad's visible
  // surface through the builder.
  static std::unique_ptr<Light> create(const ParamSet& params, SceneBuilder& builder);

  std::optional<LightSample> sample_li(const ShadingPoint& sp, Vec2 u, LightStrategy strategy) const override;
  // The same samples as sample_li, the spherical rectangle (or the two
  // spherical triangles) built once for the receiver.
  void sample_li_n(const ShadingPoint& sp, std::span<const Vec2> u, LightStrategy strategy,
                   std::span<std::optional<LightSample>> out) const override;
  float pdf_li(const ShadingPoint& sp, Vec3 wi, const LightHit& hit, LightStrategy strategy) const override;
  // L seen from the side of normal(), 0 from behind.
  Rgb le(Vec3 wi, const LightHit& hit) const override;
  bool is_delta() const override { return false; }
  float power() const override { return kPi * m_area * luminance(m_radiance); }
  std::string name() const override { return "quad"; }
  // A point light at the centre with intensity L A max(0, n.w) (stand_in.h).
  StandIn stand_in() const override;

  Vec3 corner() const { return m_corner; }
  Vec3 edge_u() const { return m_edge_u; }
  Vec3 edge_v() const { return m_edge_v; }
  Vec3 normal() const { return m_normal; }
  Rgb radiance() const { return m_radiance; }
  float area() const { return m_area; }
  // Solid angle of the quad seen from p (0 from behind or in its plane).
  double solid_angle(Vec3 p) const;

 private:
  bool faces(Vec3 p) const;
  // The solid angle Best samples uniformly from p, or 0 where it uses area
  // sampling instead.
  double warp_solid_angle(Vec3 p) const;
  std::optional<LightSample> sample_area(const ShadingPoint& sp, Vec2 u) const;
  // The solid-angle warps; *fallback is set when the solid angle is outside
  // their accurate range (then nothing is sampled).
  std::optional<LightSample> sample_rectangle(const ShadingPoint& sp, Vec2 u, bool* fallback) const;
  std::optional<LightSample> sample_triangles(const ShadingPoint& sp, Vec2 u, bool* fallback) const;
  std::optional<LightSample> sample_in_triangles(const ShadingPoint& sp, const SphericalTriangle& first,
                                                 const SphericalTriangle& second, Vec2 u) const;
  std::optional<LightSample> to_sample(const ShadingPoint& sp, Vec3 point, double omega) const;
  float area_pdf(Vec3 wi, const LightHit& hit) const;

  Vec3 m_corner, m_edge_u, m_edge_v, m_normal;
  Rgb m_radiance;
  float m_area;
  bool m_rectangle;  // edges orthogonal: the spherical-rectangle warp applies
  RectangleFrame m_frame;  // the warp's viewpoint-independent part (rectangles)
};

}  // namespace radiant
