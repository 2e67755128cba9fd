#include "bsdfs/lambert.h"

#include <radiant/sampling.h>
#include <radiant/params.h>

namespace radiant {

std::unique_ptr<Bsdf> Lambert::create(const ParamSet& params) {
  return std::make_unique<Lambert>(params.get_albedo("albedo", Rgb(0.8f)));
}

Rgb Lambert::eval(Vec3 wo, Vec3 wi) const {
  if (!same_hemisphere_above(wo, wi)) return Rgb(0.0f);
  return m_albedo * kInvPi;  // constant_value()
}

std::optional<BsdfSample> Lambert::sample(Vec3 wo, float, Vec2 u) const {
  if (wo.z <= 0.0f) return std::nullopt;
  return sample_for(wo, square_to_cosine_hemisphere(u));
}

float Lambert::pdf(Vec3 wo, Vec3 wi) const {
  if (!same_hemisphere_above(wo, wi)) return 0.0f;
  return cosine_hemisphere_pdf(wi);
}

}  // namespace radiant
