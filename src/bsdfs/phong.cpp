#include "bsdfs/phong.h"

#include "bsdfs/energy.h"

#include <radiant/sampling.h>
#include <radiant/params.h>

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

std::unique_ptr<Bsdf> Phong::create(const ParamSet& params, SceneBuilder& builder) {
  const Rgb kd = params.get_albedo("diffuse", Rgb(0.5f));
  const Rgb ks = params.get_albedo("specular", Rgb(0.3f));
  const float p = params.get_non_negative("exponent", 20.0f);
  const PhongVariant variant = parse_phong_variant(params, "variant");
  check_energy(params, kd, ks, max_lobe_albedo(p, variant), "phong/" + to_string(variant), builder);
  return std::make_unique<Phong>(kd, ks, p, variant);
}

namespace {
// cos(alpha)^p with cos(alpha) = r.wo, r = 2 (n.wi) n - wi = (-wi.x, -wi.y,
// wi.z): symmetric in wo and wi; 0 where cos(alpha) <= 0. From
// 1 - cos(alpha) = |r - wo|^2 / 2, which keeps its precision where the lobe
// is sharp: cos(alpha) itself, rounded to a float, put a 1% error on a lobe
// of exponent 1e5 (docs/robustness.md).
inline float cos_alpha_power(Vec3 wo, Vec3 wi, float p) {
  const Vec3 d(-wi.x - wo.x, -wi.y - wo.y, wi.z - wo.z);
  return pow_one_minus(0.5f * glm::dot(d, d), p);
}
}  // namespace

float Phong::lobe(Vec3 wo, Vec3 wi) const {
  const float value = m_norm * cos_alpha_power(wo, wi, m_exponent);
  if (!(value > 0.0f)) return 0.0f;
  return m_variant == PhongVariant::Classic ? value / wi.z : value;
}

float Phong::lobe_pdf(Vec3 wo, Vec3 wi) const {
  return (m_exponent + 1.0f) * kInvTwoPi * cos_alpha_power(wo, wi, m_exponent);
}

std::optional<Vec3> Phong::sample_lobe(Vec3 wo, Vec2 u) const {
  // Power-cosine about the mirror direction of wo.
  const Frame mirror = Frame::from_normal(Vec3(-wo.x, -wo.y, wo.z));
  return mirror.to_world(square_to_power_cosine(u, m_exponent));
}

}  // namespace radiant
