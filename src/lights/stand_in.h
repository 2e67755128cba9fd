// The point light that stands in for an extended light in the classic local
// models (docs/shading_modes.md): a delta light at `position` whose
// intensity (W/sr) towards the unit direction w (from the light outwards) is
// the far field of the emitter it replaces,
//   I(w) = I_iso + sum_k (L A)_k max(0, n_k . w),
// with I_iso = L pi r^2 for a sphere light of radiance L and radius r (a
// uniform sphere looks the same from every side) and one term per flat
// one-sided emitter of radiance L, area A and normal n (I = L A cos theta).
// A receiver at distance d gets li = I(-wi) / d^2, exactly the irradiance of
// a point light (SPEC.md). The shadow ray stops `clearance` short of the
// position, at the surface of a sphere light whose centre it stands at.
#pragma once

#include <radiant/light.h>

#include <vector>

namespace radiant {

class StandInPointLight final : public Light {
 public:
  // One flat emitter: unit normal n and radiance times area L A (W/sr).
  struct Face {
    Vec3 n;
    Rgb radiance_area;
  };
  StandInPointLight(Vec3 position, Rgb isotropic, std::vector<Face> faces, float clearance);

  std::optional<LightSample> sample_li(const ShadingPoint& sp, Vec2 u, LightStrategy strategy) const override;
  float pdf_li(const ShadingPoint&, Vec3, const LightHit&, LightStrategy) const override { return 0.0f; }
  bool is_delta() const override { return true; }
  // 4 pi I_iso + pi sum_k (L A)_k (luminance), the power of the emitter.
  float power() const override;
  std::string name() const override { return "stand-in point"; }

  Vec3 position() const { return m_position; }
  // I(w), w a unit direction leaving the light.
  Rgb intensity(Vec3 w) const;
  // The number of cosine terms (the cost of one evaluation).
  size_t face_count() const { return m_faces.size(); }

 private:
  Vec3 m_position;
  Rgb m_isotropic;
  std::vector<Face> m_faces;
  float m_clearance;
};

}  // namespace radiant
