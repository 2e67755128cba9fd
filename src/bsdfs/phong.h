// The Phong reflection model in the three variants of SPEC.md, plus a
// Lambertian diffuse part. Local shading frame (normal +z), wo towards the
// viewer, wi towards the light, r = 2 (n.wi) n - wi, cos(alpha) = max(0, r.wo):
//   classic:    f_s = ks cos(alpha)^p / cos(theta_i)   (Phong 1975, the
//               course's term; the radiance carries no cosine; NOT reciprocal)
//   modified:   f_s = ks cos(alpha)^p                  (Lewis 1994; reciprocal)
//   normalized: f_s = ks (p + 2) / (2 pi) cos(alpha)^p (Lewis 1994; reciprocal)
//   f = kd / pi + f_s, zero below the horizon; units sr^-1.
// Sampling: the diffuse part by the cosine-weighted hemisphere, the lobe as a
// power-cosine about the mirror direction of wo, chosen with probabilities
// proportional to the luminance of kd and of ks times the lobe's albedo at
// normal incidence. pdf() is per unit solid angle and is exactly the density
// sample() draws from (the mass the lobe puts below the horizon is returned
// as a failed sample).
#pragma once

#include "bsdfs/diffuse_lobe.h"

namespace radiant {

class SceneBuilder;

class Phong final : public DiffuseLobeBsdf {
 public:
  Phong(Rgb diffuse, Rgb specular, float exponent, PhongVariant variant);
  // Scene type "phong": diffuse, specular, exponent, variant (default
  // normalized). Throws InputError when the material would reflect more than
  // it receives (see max_lobe_albedo).
  static std::unique_ptr<Bsdf> create(const ParamSet& params, SceneBuilder& builder);  // builder: the energy rule

  // The largest directional albedo of the lobe with ks = 1 over all viewing
  // directions (at normal incidence): normalized 1, modified 2 pi / (p + 2),
  // classic 2 pi / (p + 1). The energy rule is kd + ks * this <= 1 per channel.
  static float max_lobe_albedo(float exponent, PhongVariant variant);

  std::string name() const override { return "phong/" + to_string(m_variant); }

 private:
  float lobe(Vec3 wo, Vec3 wi) const override;
  float lobe_pdf(Vec3 wo, Vec3 wi) const override;
  std::optional<Vec3> sample_lobe(Vec3 wo, Vec2 u) const override;
};

}  // namespace radiant
