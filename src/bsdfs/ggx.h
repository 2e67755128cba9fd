// A microfacet BRDF over a Lambertian base. Local shading frame (normal +z,
// x along the surface tangent), wo towards the viewer, wi towards the
// light, h = normalize(wo + wi); units sr^-1.
//   Trowbridge-Reitz (GGX) distribution, anisotropic (Walter et al. 2007;
//   Heitz 2014): D(h) = 1 / (pi au av (hx^2/au^2 + hy^2/av^2 + hz^2)^2);
//   height-correlated Smith masking-shadowing (Heitz 2014):
//   G2 = 1 / (1 + Lambda(wo) + Lambda(wi)),
//   Lambda(w) = (sqrt(1 + (au^2 wx^2 + av^2 wy^2) / wz^2) - 1) / 2;
//   Schlick's Fresnel with F0 = specular: F(c) = F0 + (1 - F0)(1 - c)^5.
//   f = D G2 F(wo.h) / (4 cos(theta_o) cos(theta_i))
//     + diffuse / pi (1 - F(cos(theta_o))) (1 - F(cos(theta_i)))
// The base is weighted by the light the Fresnel term lets through on the way
// in and out (reciprocal), so any diffuse and specular in [0, 1] reflect at
// most what they receive (checked numerically in tests/bsdfs/ggx_test.cpp).
// Sampling: the half vector from the distribution of visible normals (Heitz
// 2018, "Sampling the GGX Distribution of Visible Normals"),
// pdf(wi) = G1(wo) D(h) / (4 cos(theta_o)), or the base by the cosine-
// weighted hemisphere; the lobe is chosen with probability proportional to
// the luminance of F(cos(theta_o)) against that of diffuse (1 - F), kept in
// [0.1, 0.9], and 1 without a base. pdf() is per unit solid angle and exactly
// what sample() draws from.
#pragma once

#include <radiant/bsdf.h>

namespace radiant {

class ParamSet;

class Ggx final : public Bsdf {
 public:
  // alpha_u along the local x axis (the surface tangent), alpha_v along y.
  Ggx(Rgb diffuse, Rgb specular, float alpha_u, float alpha_v);
  // Scene type "ggx": diffuse (default 0), specular (F0, default 0.04),
  // alpha (default 0.2) or alpha_u and alpha_v, each in [0.001, 1].
  static std::unique_ptr<Bsdf> create(const ParamSet& params);

  Rgb eval(Vec3 wo, Vec3 wi) const override;
  std::optional<BsdfSample> sample(Vec3 wo, float u_lobe, Vec2 u) const override;
  float pdf(Vec3 wo, Vec3 wi) const override;
  Rgb diffuse_albedo() const override { return m_diffuse; }
  std::string name() const override { return "ggx"; }
  Rgb eval_specular(Vec3 wo, Vec3 wi) const override;

  Rgb diffuse() const { return m_diffuse; }
  Rgb specular() const { return m_specular; }
  float alpha_u() const { return m_alpha_u; }
  float alpha_v() const { return m_alpha_v; }

  // The pieces, public for the tests. D per unit solid angle of h, over the
  // projected area (int D(h) h.z dh = 1).
  float distribution(Vec3 h) const;
  float lambda(Vec3 w) const;
  // A visible normal for wo (Heitz 2018), density G1(wo) max(0, wo.h) D(h) / wo.z.
  Vec3 sample_visible_normal(Vec3 wo, Vec2 u) const;

 private:
  Rgb fresnel(float cos_theta) const;
  float lobe_probability(Vec3 wo) const;

  Rgb m_diffuse, m_specular;
  float m_alpha_u, m_alpha_v;
};

}  // namespace radiant
