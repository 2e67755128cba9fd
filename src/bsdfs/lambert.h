// Lambertian reflection f = albedo / pi, sampled by the cosine-weighted
// hemisphere.
#pragma once

#include <radiant/bsdf.h>

namespace radiant {

class ParamSet;

class Lambert final : public Bsdf {
 public:
  explicit Lambert(Rgb albedo) : m_albedo(albedo) {}
  static std::unique_ptr<Bsdf> create(const ParamSet& params);

  Rgb eval(Vec3 wo, Vec3 wi) const override;
  std::optional<BsdfSample> sample(Vec3 wo, float u_lobe, Vec2 u) const override;
  float pdf(Vec3 wo, Vec3 wi) const override;
  Rgb diffuse_albedo() const override { return m_albedo; }
  std::optional<Rgb> constant_value() const override { return m_albedo * kInvPi; }
  std::string name() const override { return "lambert"; }

 private:
  Rgb m_albedo;
};

}  // namespace radiant
