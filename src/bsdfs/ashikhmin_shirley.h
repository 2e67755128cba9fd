// The anisotropic Phong BRDF of Ashikhmin and Shirley (2000), "An
// Anisotropic Phong BRDF Model". Local shading frame (normal +z, x = u along
// the surface tangent, y = v), k1 = wo towards the viewer, k2 = wi towards
// the light, h = normalize(k1 + k2); units sr^-1.
//   specular: sqrt((nu + 1)(nv + 1)) / (8 pi)
//             (n.h)^((nu (h.u)^2 + nv (h.v)^2) / (1 - (n.h)^2))
//             / ((h.k) max(n.k1, n.k2)) F(h.k),
//             F(c) = Rs + (1 - Rs)(1 - c)^5 (Schlick);
//   diffuse:  28 Rd / (23 pi) (1 - Rs) (1 - (1 - n.k1 / 2)^5)(1 - (1 - n.k2 / 2)^5),
// with Rd = diffuse, Rs = specular, nu along the tangent and nv across it
// (a larger exponent along u makes the highlight narrow along u, so it
// stretches along v). Reciprocal. The diffuse term's directional albedo is
// exactly Rd (1 - Rs)(1 - (1 - cos(theta_o)/2)^5).
// Sampling: the half vector from the paper's distribution
// pdf_h = sqrt((nu + 1)(nv + 1)) / (2 pi) (n.h)^(nu cos^2(phi) + nv sin^2(phi)),
// pdf(wi) = pdf_h / (4 wo.h), or the diffuse term by the cosine-weighted
// hemisphere; the lobe is chosen with probability proportional to the
// luminance of Rs against that of Rd (1 - Rs), kept in [0.1, 0.9] (the lobe
// is never black: Schlick's F reaches 1 at grazing angles even for Rs = 0);
// 1 when Rd (1 - Rs) is black. pdf() is per unit solid angle and exactly
// what sample() draws.
#pragma once

#include <radiant/bsdf.h>

namespace radiant {

class ParamSet;

class AshikhminShirley final : public Bsdf {
 public:
  AshikhminShirley(Rgb diffuse, Rgb specular, float nu, float nv);
  // Scene type "ashikhmin_shirley": diffuse (Rd, default 0.5), specular (Rs,
  // default 0.05), nu and nv (default 100; each in [0, 1e6]). Any Rd and Rs
  // in [0, 1] are accepted (see docs/materials.md for the energy check).
  static std::unique_ptr<Bsdf> create(const ParamSet& params);

  Rgb eval(Vec3 wo, Vec3 wi) const override;
  std::optional<BsdfSample> sample(Vec3 wo, float u_lobe, Vec2 u) const override;
  float pdf(Vec3 wo, Vec3 wi) const override;
  Rgb diffuse_albedo() const override { return m_diffuse; }
  std::string name() const override { return "ashikhmin_shirley"; }
  Rgb eval_specular(Vec3 wo, Vec3 wi) const override;
  // The coupled diffuse term alone.
  Rgb eval_diffuse(Vec3 wo, Vec3 wi) const;

  Rgb diffuse() const { return m_diffuse; }
  Rgb specular() const { return m_specular; }
  float nu() const { return m_nu; }
  float nv() const { return m_nv; }

  // The half vector's density per unit solid angle of h, and its sampler.
  float half_vector_pdf(Vec3 h) const;
  Vec3 sample_half_vector(Vec2 u) const;

 private:
  float exponent(Vec3 h) const;  // nu cos^2(phi_h) + nv sin^2(phi_h)

  Rgb m_diffuse, m_specular;
  float m_nu, m_nv;
  float m_lobe_probability;
};

}  // namespace radiant
