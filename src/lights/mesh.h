// Triangle-mesh area light: every triangle emits its radiance L_i
// (W/(m^2 sr)) on the side of its counter-clockwise geometric normal only.
// Made from a "mesh" light (an OBJ file and one radiance) or from the faces
// of an OBJ shape whose MTL material has a non-zero Ke (one radiance per
// face). The mesh is owned by the scene.
// A sample first picks a triangle with probability P_i proportional to
// area_i * luminance(L_i), then (densities per unit solid angle):
//  - Best: uniform over the triangle's solid angle Omega_i (Arvo 1995),
//    pdf P_i / Omega_i; where Omega_i < kMinSphericalSolidAngle or
//    Omega_i > kMaxSphericalTriangleSolidAngle (spherical.h) the warp is
//    inaccurate and that triangle is area sampled instead;
//  - Area: uniform over the triangle's area, pdf P_i / area_i converted to
//    solid angle by dist^2 / cos(theta_light).
// pdf_li needs LightHit::prim, the triangle the ray actually hit.
#pragma once

#include <radiant/light.h>
#include <radiant/sampling.h>

#include <vector>

namespace radiant {

class ParamSet;
class SceneBuilder;
struct TriangleMesh;

class MeshLight final : public Light {
 public:
  // `face_radiance` holds one entry for all triangles or one per triangle.
  MeshLight(const TriangleMesh* mesh, std::vector<Rgb> face_radiance);
  // Reads file and radiance; adds the mesh as the light's visible surface.
  static std::unique_ptr<Light> create(const ParamSet& params, SceneBuilder& builder);

  std::optional<LightSample> sample_li(const ShadingPoint& sp, Vec2 u, LightStrategy strategy) const override;
  float pdf_li(const ShadingPoint& sp, Vec3 wi, const LightHit& hit, LightStrategy strategy) const override;
  // L_prim on the front side of triangle hit.prim, 0 from behind.
  Rgb le(Vec3 wi, const LightHit& hit) const override;
  bool is_delta() const override { return false; }
  bool can_occlude_own_samples() const override { return true; }
  // pi * sum_i area_i * luminance(L_i).
  float power() const override { return m_power; }
  std::string name() const override { return "mesh"; }
  // Up to kMaxStandIns point lights, one per run of consecutive triangles of
  // about equal area, each on the triangle nearest the run's centroid with
  // the run's far-field intensity sum_i L_i A_i max(0, n_i.w) (stand_in.h),
  // its normals summed in at most 96 bins (docs/shading_modes.md).
  StandIn stand_in() const override;
  static constexpr int kMaxStandIns = 16;

  const TriangleMesh& mesh() const { return *m_mesh; }
  Rgb triangle_radiance(size_t tri) const { return m_radiance.size() == 1 ? m_radiance[0] : m_radiance[tri]; }
  // Probability with which a sample picks triangle tri.
  float triangle_probability(size_t tri) const { return m_select.probability(static_cast<int>(tri)); }

 private:
  // Triangle tri's solid angle from p when Best uses the spherical warp for
  // it; 0 when it is area sampled instead (or seen from behind).
  double warp_solid_angle(size_t tri, Vec3 p) const;
  bool faces(size_t tri, Vec3 p) const;

  const TriangleMesh* m_mesh;
  std::vector<Rgb> m_radiance;
  std::vector<float> m_area;
  std::vector<Vec3> m_normal;  // per triangle, counter-clockwise
  Distribution1D m_select;
  float m_power = 0.0f;
};

}  // namespace radiant
