#include "bsdfs/diffuse_lobe.h"

#include <radiant/sampling.h>
#include <radiant/params.h>

namespace radiant {

PhongVariant parse_phong_variant(const ParamSet& params, const std::string& key) {
  const std::string v = params.get_string(key, "normalized");
  if (v == "classic") return PhongVariant::Classic;
  if (v == "modified") return PhongVariant::Modified;
  if (v == "normalized") return PhongVariant::Normalized;
  params.fail(key, "expected \"classic\", \"modified\" or \"normalized\", got \"" + v + "\"");
}

std::string to_string(PhongVariant variant) {
  switch (variant) {
    case PhongVariant::Classic: return "classic";
    case PhongVariant::Modified: return "modified";
    case PhongVariant::Normalized: return "normalized";
  }
  return "normalized";
}

DiffuseLobeBsdf::DiffuseLobeBsdf(Rgb diffuse, Rgb specular, float exponent, PhongVariant variant, float norm,
                                 float normal_lobe_albedo)
    : m_diffuse(diffuse), m_specular(specular), m_exponent(exponent), m_variant(variant), m_norm(norm) {
  // Lobe selection by albedo (luminance), the lobe's taken at normal incidence.
  const float w_lobe = luminance(specular) * normal_lobe_albedo;
  const float w_diffuse = luminance(diffuse);
  m_lobe_probability = w_lobe + w_diffuse > 0.0f ? w_lobe / (w_lobe + w_diffuse) : 0.0f;
}

Rgb DiffuseLobeBsdf::eval_specular(Vec3 wo, Vec3 wi) const {
  if (!same_hemisphere_above(wo, wi)) return Rgb(0.0f);
  return m_specular * lobe(wo, wi);
}

Rgb DiffuseLobeBsdf::eval(Vec3 wo, Vec3 wi) const {
  if (!same_hemisphere_above(wo, wi)) return Rgb(0.0f);
  return m_diffuse * kInvPi + m_specular * lobe(wo, wi);
}

float DiffuseLobeBsdf::pdf(Vec3 wo, Vec3 wi) const {
  if (!same_hemisphere_above(wo, wi)) return 0.0f;
  const float lobe_density = m_lobe_probability > 0.0f ? lobe_pdf(wo, wi) : 0.0f;
  return m_lobe_probability * lobe_density + (1.0f - m_lobe_probability) * cosine_hemisphere_pdf(wi);
}

std::optional<BsdfSample> DiffuseLobeBsdf::sample(Vec3 wo, float u_lobe, Vec2 u) const {
  if (wo.z <= 0.0f) return std::nullopt;
  if (u_lobe < m_lobe_probability) {
    const auto wi = sample_lobe(wo, u);
    if (!wi) return std::nullopt;
    return sample_for(wo, *wi);
  }
  return sample_for(wo, square_to_cosine_hemisphere(u));
}

}  // namespace radiant
