// What Phong and Blinn-Phong share: a Lambertian diffuse part plus one
// specular lobe in the variants of SPEC.md (classic, modified, normalized),
//   f(wo, wi) = kd / pi + ks lobe(wo, wi),   zero below the horizon, sr^-1,
// sampled by choosing the lobe with a probability proportional to the
// luminance of ks times the lobe's albedo at normal incidence (else the
// cosine-weighted hemisphere). pdf() is per unit solid angle and exactly the
// density sample() draws from. The models supply only their lobe, its
// sampling density and its sampling.
#pragma once

#include <radiant/bsdf.h>

#include <string>

namespace radiant {

class ParamSet;

enum class PhongVariant { Classic, Modified, Normalized };

// "classic" | "modified" | "normalized"; ParamSet::fail otherwise.
PhongVariant parse_phong_variant(const ParamSet& params, const std::string& key);
std::string to_string(PhongVariant variant);

class DiffuseLobeBsdf : public Bsdf {
 public:
  Rgb eval(Vec3 wo, Vec3 wi) const final;
  Rgb eval_specular(Vec3 wo, Vec3 wi) const final;
  std::optional<BsdfSample> sample(Vec3 wo, float u_lobe, Vec2 u) const final;
  float pdf(Vec3 wo, Vec3 wi) const final;
  Rgb diffuse_albedo() const final { return m_diffuse; }

  Rgb diffuse() const { return m_diffuse; }
  Rgb specular() const { return m_specular; }
  float exponent() const { return m_exponent; }
  PhongVariant variant() const { return m_variant; }
  // Probability that sample() draws from the lobe rather than the diffuse part.
  float lobe_probability() const { return m_lobe_probability; }

 protected:
  // norm: the lobe's constant factor; normal_lobe_albedo: its directional
  // albedo with ks = 1 at normal incidence, which weighs the lobe choice.
  DiffuseLobeBsdf(Rgb diffuse, Rgb specular, float exponent, PhongVariant variant, float norm,
                  float normal_lobe_albedo);

  // The lobe per unit ks, without the cosine, for wo and wi above the horizon.
  virtual float lobe(Vec3 wo, Vec3 wi) const = 0;
  // The solid-angle density of sample_lobe() at wi (wo, wi above the horizon).
  virtual float lobe_pdf(Vec3 wo, Vec3 wi) const = 0;
  // A direction drawn from the lobe's sampling density, or nothing.
  virtual std::optional<Vec3> sample_lobe(Vec3 wo, Vec2 u) const = 0;

  Rgb m_diffuse, m_specular;
  float m_exponent;
  PhongVariant m_variant;
  float m_norm;
  float m_lobe_probability;
};

}  // namespace radiant
