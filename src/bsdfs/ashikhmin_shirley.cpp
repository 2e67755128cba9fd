#include "bsdfs/ashikhmin_shirley.h"

#include <radiant/sampling.h>
#include <radiant/params.h>

namespace radiant {

namespace {
float read_exponent(const ParamSet& params, const std::string& key) {
  const float n = params.get_non_negative(key, 100.0f);
  if (n > 1e6f) params.fail(key, "exponent must lie in [0, 1e6]");
  return n;
}
inline float pow5(float x) { return (x * x) * (x * x) * x; }
}  // namespace

AshikhminShirley::AshikhminShirley(Rgb diffuse, Rgb specular, float nu, float nv)
    : m_diffuse(diffuse), m_specular(specular), m_nu(nu), m_nv(nv) {
  const float w_spec = luminance(specular), w_diff = luminance(diffuse * (Rgb(1.0f) - specular));
  // The lobe is never black (Schlick's F reaches 1 at grazing angles even
  // for Rs = 0), so it keeps at least 0.1 unless there is nothing else.
  m_lobe_probability = w_diff <= 0.0f ? 1.0f : std::clamp(w_spec / (w_spec + w_diff), 0.1f, 0.9f);
}

std::unique_ptr<Bsdf> AshikhminShirley::create(const ParamSet& params) {
  const Rgb rd = params.get_albedo("diffuse", Rgb(0.5f));
  const Rgb rs = params.get_albedo("specular", Rgb(0.05f));
  const float nu = read_exponent(params, "nu"), nv = read_exponent(params, "nv");
  return std::make_unique<AshikhminShirley>(rd, rs, nu, nv);
}

float AshikhminShirley::exponent(Vec3 h) const {
  const float s2 = h.x * h.x + h.y * h.y;
  if (!(s2 > 0.0f)) return 0.5f * (m_nu + m_nv);  // at h = n the power is 1 anyway
  return (m_nu * h.x * h.x + m_nv * h.y * h.y) / s2;
}

float AshikhminShirley::half_vector_pdf(Vec3 h) const {
  if (h.z <= 0.0f) return 0.0f;
  // (n.h)^e from 1 - n.h (sampling.h): exact to float precision at e = 1e5.
  return std::sqrt((m_nu + 1.0f) * (m_nv + 1.0f)) * kInvTwoPi * pow_one_minus(one_minus_cos_theta(h), exponent(h));
}

Vec3 AshikhminShirley::sample_half_vector(Vec2 u) const {
  // phi in the first quadrant by the paper's equation, mirrored into the
  // quadrant u.x falls in; then cos(theta) by inverting its power law.
  const float q4 = std::min(4.0f * u.x, 3.9999998f);
  const int quadrant = static_cast<int>(q4);
  const float t = q4 - float(quadrant);
  const float ratio = std::sqrt((m_nu + 1.0f) / (m_nv + 1.0f));
  const float phi0 = std::atan(ratio * std::tan(0.5f * kPi * t));
  float phi = phi0;
  if (quadrant == 1) phi = kPi - phi0;
  if (quadrant == 2) phi = kPi + phi0;
  if (quadrant == 3) phi = kTwoPi - phi0;
  const float c = std::cos(phi), s = std::sin(phi);
  const float e = m_nu * c * c + m_nv * s * s;
  // 1 - cos(theta) = 1 - (1 - u)^(1/(e+1)) without the cancellation near 1.
  const float omc = std::min(-std::expm1(std::log1p(-u.y) / (e + 1.0f)), 1.0f);
  const float cos_theta = 1.0f - omc;
  const float sin_theta = safe_sqrt(omc * (2.0f - omc));
  return {sin_theta * c, sin_theta * s, cos_theta};
}

Rgb AshikhminShirley::eval_specular(Vec3 wo, Vec3 wi) const {
  if (!same_hemisphere_above(wo, wi)) return Rgb(0.0f);
  const Vec3 h = glm::normalize(wo + wi);
  const float k_h = glm::dot(wo, h);
  if (!(h.z > 0.0f) || !(k_h > 0.0f)) return Rgb(0.0f);
  const Rgb f = m_specular + (Rgb(1.0f) - m_specular) * pow5(1.0f - k_h);
  const float lobe = std::sqrt((m_nu + 1.0f) * (m_nv + 1.0f)) / (8.0f * kPi) *
                     pow_one_minus(one_minus_cos_theta(h), exponent(h)) / (k_h * std::max(wo.z, wi.z));
  return f * lobe;
}

Rgb AshikhminShirley::eval_diffuse(Vec3 wo, Vec3 wi) const {
  if (!same_hemisphere_above(wo, wi)) return Rgb(0.0f);
  const float a = 1.0f - pow5(1.0f - 0.5f * wo.z), b = 1.0f - pow5(1.0f - 0.5f * wi.z);
  return m_diffuse * (Rgb(1.0f) - m_specular) * (28.0f / (23.0f * kPi) * a * b);
}

Rgb AshikhminShirley::eval(Vec3 wo, Vec3 wi) const { return eval_diffuse(wo, wi) + eval_specular(wo, wi); }

float AshikhminShirley::pdf(Vec3 wo, Vec3 wi) const {
  if (!same_hemisphere_above(wo, wi)) return 0.0f;
  float spec = 0.0f;
  if (m_lobe_probability > 0.0f) {
    const Vec3 h = glm::normalize(wo + wi);
    const float wo_h = glm::dot(wo, h);
    if (wo_h > 0.0f) spec = half_vector_pdf(h) / (4.0f * wo_h);
  }
  return m_lobe_probability * spec + (1.0f - m_lobe_probability) * cosine_hemisphere_pdf(wi);
}

std::optional<BsdfSample> AshikhminShirley::sample(Vec3 wo, float u_lobe, Vec2 u) const {
  if (wo.z <= 0.0f) return std::nullopt;
  Vec3 wi;
  if (u_lobe < m_lobe_probability) {
    const Vec3 h = sample_half_vector(u);
    if (glm::dot(wo, h) <= 0.0f) return std::nullopt;
    wi = reflect(wo, h);
  } else {
    wi = square_to_cosine_hemisphere(u);
  }
  return sample_for(wo, wi);
}

}  // namespace radiant
