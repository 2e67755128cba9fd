#include "bsdfs/phong.h"

#include "bsdfs/energy.h"

#include <radiant/sampling.h>
#include <radiant/scene_file.h>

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

float Phong::max_lobe_albedo(float p, PhongVariant variant) {
  switch (variant) {
    case PhongVariant::Classic: return kTwoPi / (p + 1.0f);  // the full lobe, cosine-free
    case PhongVariant::Modified: return kTwoPi / (p + 2.0f);
    case PhongVariant::Normalized: return 1.0f;
  }
  return 1.0f;
}

Phong::Phong(Rgb diffuse, Rgb specular, float exponent, PhongVariant variant)
    : m_diffuse(diffuse), m_specular(specular), m_exponent(exponent), m_variant(variant) {
  m_norm = variant == PhongVariant::Normalized ? (exponent + 2.0f) * kInvTwoPi : 1.0f;
  // Lobe selection by albedo (luminance), the lobe's taken at normal incidence.
  const float w_lobe = luminance(specular) * max_lobe_albedo(exponent, variant);
  const float w_diffuse = luminance(diffuse);
  m_lobe_probability = w_lobe + w_diffuse > 0.0f ? w_lobe / (w_lobe + w_diffuse) : 0.0f;
}

std::unique_ptr<Bsdf> Phong::create(const ParamSet& params) {
  const Rgb kd = params.get_albedo("diffuse", Rgb(0.5f));
  const Rgb ks = params.get_albedo("specular", Rgb(0.3f));
  const float p = params.get_non_negative("exponent", 20.0f);
  const PhongVariant variant = parse_phong_variant(params, "variant");
  check_energy(params, kd, ks, max_lobe_albedo(p, variant), "phong/" + to_string(variant));
  return std::make_unique<Phong>(kd, ks, p, variant);
}

namespace {
// cos(alpha) = r.wo with r = 2 (n.wi) n - wi; symmetric in wo and wi.
inline float cos_alpha(Vec3 wo, Vec3 wi) { return 2.0f * wi.z * wo.z - glm::dot(wi, wo); }
}  // namespace

float Phong::lobe(Vec3 wo, Vec3 wi) const {
  const float c = cos_alpha(wo, wi);
  if (!(c > 0.0f)) return 0.0f;
  const float value = m_norm * std::pow(std::min(c, 1.0f), m_exponent);
  return m_variant == PhongVariant::Classic ? value / wi.z : value;
}

Rgb Phong::eval_specular(Vec3 wo, Vec3 wi) const {
  if (!same_hemisphere_above(wo, wi)) return Rgb(0.0f);
  return m_specular * lobe(wo, wi);
}

Rgb Phong::eval(Vec3 wo, Vec3 wi) const {
  if (!same_hemisphere_above(wo, wi)) return Rgb(0.0f);
  return m_diffuse * kInvPi + m_specular * lobe(wo, wi);
}

float Phong::pdf(Vec3 wo, Vec3 wi) const {
  if (!same_hemisphere_above(wo, wi)) return 0.0f;
  const float c = std::min(cos_alpha(wo, wi), 1.0f);
  const float lobe_pdf = c > 0.0f ? (m_exponent + 1.0f) * kInvTwoPi * std::pow(c, m_exponent) : 0.0f;
  return m_lobe_probability * lobe_pdf + (1.0f - m_lobe_probability) * cosine_hemisphere_pdf(wi);
}

std::optional<BsdfSample> Phong::sample(Vec3 wo, float u_lobe, Vec2 u) const {
  if (wo.z <= 0.0f) return std::nullopt;
  Vec3 wi;
  if (u_lobe < m_lobe_probability) {
    // Power-cosine about the mirror direction of wo.
    const Frame mirror = Frame::from_normal(Vec3(-wo.x, -wo.y, wo.z));
    wi = mirror.to_world(square_to_power_cosine(u, m_exponent));
  } else {
    wi = square_to_cosine_hemisphere(u);
  }
  return sample_for(wo, wi);
}

}  // namespace radiant
