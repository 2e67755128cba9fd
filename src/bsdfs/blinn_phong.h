// The Blinn-Phong reflection model (Blinn 1977) in the variants of SPEC.md,
// plus a Lambertian diffuse part. Local shading frame (normal +z), wo towards
// the viewer, wi towards the light, h = normalize(wi + wo):
//   classic:    f_s = ks (n.h)^p / cos(theta_i)   (NOT reciprocal)
//   modified:   f_s = ks (n.h)^p                  (reciprocal)
//   normalized: f_s = ks (p + 8) / (8 pi) (n.h)^p (reciprocal; the usual
//               approximate normalization, albedo up to ~1.07 for ks = 1)
//   f = kd / pi + f_s, zero below the horizon; units sr^-1.
// Sampling: the half vector from a power-cosine about the normal,
// pdf(wi) = pdf_h(h) / (4 wo.h), or the diffuse part by the cosine-weighted
// hemisphere, chosen with probabilities proportional to the luminance of kd
// and of ks times the lobe's albedo at normal incidence. pdf() is per unit
// solid angle and exactly what sample() draws from.
#pragma once

#include "bsdfs/diffuse_lobe.h"

namespace radiant {

class SceneBuilder;

class BlinnPhong final : public DiffuseLobeBsdf {
 public:
  BlinnPhong(Rgb diffuse, Rgb specular, float exponent, PhongVariant variant);
  // Scene type "blinn_phong": diffuse, specular, exponent, variant (default
  // normalized). Throws InputError when the material would reflect more than
  // it receives (see max_lobe_albedo).
  static std::unique_ptr<Bsdf> create(const ParamSet& params, SceneBuilder& builder);  // builder: the energy rule

  // The lobe's directional albedo with ks = 1 at normal incidence (closed
  // form), and its largest value over viewing angles 0..89 degrees (numerical
  // quadrature: within 1e-4 of the closed forms for exponents >= 1, 0.5%
  // high for the classic variant at exponent 0). The energy rule is
  // kd + ks * max_lobe_albedo <= 1 per channel.
  static float normal_lobe_albedo(float exponent, PhongVariant variant);
  static float max_lobe_albedo(float exponent, PhongVariant variant);

  std::string name() const override { return "blinn_phong/" + to_string(m_variant); }

 private:
  float lobe(Vec3 wo, Vec3 wi) const override;
  float lobe_pdf(Vec3 wo, Vec3 wi) const override;
  std::optional<Vec3> sample_lobe(Vec3 wo, Vec2 u) const override;
};

}  // namespace radiant
