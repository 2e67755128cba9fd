#include "bsdfs/phong.h"

#include "bsdfs/energy.h"

#include <radiant/sampling.h>
#include <radiant/scene_file.h>

namespace radiant {

float Phong::max_lobe_albedo(float p, PhongVariant variant) {
  switch (variant) {
    case PhongVariant::Classic: return kTwoPi / (p + 1.0f);  // the full lobe, cosine-free
    case PhongVariant::Modified: return kTwoPi / (p + 2.0f);
    case PhongVariant::Normalized: return 1.0f;
  }
  return 1.0f;
}

Phong::Phong(Rgb diffuse, Rgb specular, float exponent, PhongVariant variant)
    : DiffuseLobeBsdf(diffuse, specular, exponent, variant,
                      variant == PhongVariant::Normalized ? (exponent + 2.0f) * kInvTwoPi : 1.0f,
                      max_lobe_albedo(exponent, variant)) {}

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

float Phong::lobe_pdf(Vec3 wo, Vec3 wi) const {
  const float c = std::min(cos_alpha(wo, wi), 1.0f);
  return c > 0.0f ? (m_exponent + 1.0f) * kInvTwoPi * std::pow(c, m_exponent) : 0.0f;
}

std::optional<Vec3> Phong::sample_lobe(Vec3 wo, Vec2 u) const {
  // Power-cosine about the mirror direction of wo.
  const Frame mirror = Frame::from_normal(Vec3(-wo.x, -wo.y, wo.z));
  return mirror.to_world(square_to_power_cosine(u, m_exponent));
}

}  // namespace radiant
