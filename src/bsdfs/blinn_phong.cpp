#include "bsdfs/blinn_phong.h"

#include "bsdfs/energy.h"

#include <radiant/sampling.h>
#include <radiant/params.h>

namespace radiant {

namespace {
float normalization(float p, PhongVariant variant) {
  return variant == PhongVariant::Normalized ? (p + 8.0f) / (8.0f * kPi) : 1.0f;
}
}  // namespace

float BlinnPhong::normal_lobe_albedo(float p, PhongVariant variant) {
  // At normal incidence theta_h = theta_i / 2. With the cosine:
  // int (n.h)^p cos(theta_i) dw = 8 pi (2^(-p/2) + p) / ((p + 2)(p + 4))
  // (the inverse of CLOSED_FORMS.md's exact normalization); without it
  // (classic): 8 pi (1 - 2^(-(p+2)/2)) / (p + 2).
  const double pd = p;
  if (variant == PhongVariant::Classic) {
    return float(8.0 * M_PI * (1.0 - std::pow(2.0, -(pd + 2.0) / 2.0)) / (pd + 2.0));
  }
  const double a = 8.0 * M_PI * (std::pow(2.0, -pd / 2.0) + pd) / ((pd + 2.0) * (pd + 4.0));
  return float(a * normalization(p, variant));
}

float BlinnPhong::max_lobe_albedo(float p, PhongVariant variant) {
  // Midpoint quadrature over half vectors drawn from their own power-cosine
  // density: the integrand f cos(theta_i) 4 (wo.h) / pdf_h is smooth apart
  // from the horizon cut.
  constexpr int kGrid = 96;
  const double scale = double(normalization(p, variant)) * 2.0 * M_PI / (double(p) + 1.0);
  double best = 0.0;
  for (int deg = 0; deg < 90; ++deg) {
    const float theta = radians(float(deg));
    const Vec3 wo(std::sin(theta), 0.0f, std::cos(theta));
    double sum = 0.0;
    for (int i = 0; i < kGrid; ++i) {
      for (int j = 0; j < kGrid; ++j) {
        const Vec2 u((i + 0.5f) / kGrid, (j + 0.5f) / kGrid);
        const Vec3 h = square_to_power_cosine(u, p);
        const float wo_h = glm::dot(wo, h);
        if (wo_h <= 0.0f) continue;
        const Vec3 wi = 2.0f * wo_h * h - wo;
        if (wi.z <= 0.0f) continue;
        sum += 4.0 * wo_h * (variant == PhongVariant::Classic ? 1.0 : wi.z);
      }
    }
    best = std::max(best, scale * sum / (kGrid * kGrid));
  }
  return float(best);
}

BlinnPhong::BlinnPhong(Rgb diffuse, Rgb specular, float exponent, PhongVariant variant)
    : DiffuseLobeBsdf(diffuse, specular, exponent, variant, normalization(exponent, variant),
                      normal_lobe_albedo(exponent, variant)) {}

std::unique_ptr<Bsdf> BlinnPhong::create(const ParamSet& params, SceneBuilder& builder) {
  const Rgb kd = params.get_albedo("diffuse", Rgb(0.5f));
  const Rgb ks = params.get_albedo("specular", Rgb(0.3f));
  const float p = params.get_non_negative("exponent", 20.0f);
  const PhongVariant variant = parse_phong_variant(params, "variant");
  if (!is_black(ks)) {
    check_energy(params, kd, ks, max_lobe_albedo(p, variant), "blinn_phong/" + to_string(variant), builder);
  }
  return std::make_unique<BlinnPhong>(kd, ks, p, variant);
}

float BlinnPhong::lobe(Vec3 wo, Vec3 wi) const {
  const Vec3 h = glm::normalize(wo + wi);
  if (!(h.z > 0.0f)) return 0.0f;
  // (n.h)^p from 1 - n.h (sampling.h): a float n.h near 1 put a 0.4% error
  // on the lobe at p = 1e5 (docs/robustness.md).
  const float value = m_norm * pow_one_minus(one_minus_cos_theta(h), m_exponent);
  return m_variant == PhongVariant::Classic ? value / wi.z : value;
}

float BlinnPhong::lobe_pdf(Vec3 wo, Vec3 wi) const {
  // pdf_h / (4 wo.h): the Jacobian of the reflection wi = 2 (wo.h) h - wo.
  const Vec3 h = glm::normalize(wo + wi);
  const float wo_h = glm::dot(wo, h);
  return h.z > 0.0f && wo_h > 0.0f ? power_cosine_pdf(h, m_exponent) / (4.0f * wo_h) : 0.0f;
}

std::optional<Vec3> BlinnPhong::sample_lobe(Vec3 wo, Vec2 u) const {
  // Half vector about the normal, reflected.
  const Vec3 h = square_to_power_cosine(u, m_exponent);
  if (glm::dot(wo, h) <= 0.0f) return std::nullopt;
  return reflect(wo, h);
}

}  // namespace radiant
