#include "bsdfs/ggx.h"

#include <radiant/sampling.h>
#include <radiant/params.h>

namespace radiant {

namespace {
float read_alpha(const ParamSet& params, const std::string& key, float fallback) {
  const float a = params.get_positive(key, fallback);
  if (a < 1e-3f || a > 1.0f) params.fail(key, "roughness must lie in [0.001, 1]");
  return a;
}
}  // namespace

Ggx::Ggx(Rgb diffuse, Rgb specular, float alpha_u, float alpha_v)
    : m_diffuse(diffuse), m_specular(specular), m_alpha_u(alpha_u), m_alpha_v(alpha_v) {}

std::unique_ptr<Bsdf> Ggx::create(const ParamSet& params) {
  const Rgb kd = params.get_albedo("diffuse", Rgb(0.0f));
  const Rgb f0 = params.get_albedo("specular", Rgb(0.04f));
  float au, av;
  if (params.has("alpha")) {
    if (params.has("alpha_u") || params.has("alpha_v")) params.fail("alpha", "give alpha or alpha_u and alpha_v, not both");
    au = av = read_alpha(params, "alpha", 0.2f);
  } else if (params.has("alpha_u") || params.has("alpha_v")) {
    if (!params.has("alpha_u") || !params.has("alpha_v")) {
      params.fail(params.has("alpha_u") ? "alpha_u" : "alpha_v", "alpha_u and alpha_v go together");
    }
    au = read_alpha(params, "alpha_u", 0.2f);
    av = read_alpha(params, "alpha_v", 0.2f);
  } else {
    au = av = 0.2f;
  }
  return std::make_unique<Ggx>(kd, f0, au, av);
}

float Ggx::distribution(Vec3 h) const {
  if (h.z <= 0.0f) return 0.0f;
  const float e = sqr(h.x / m_alpha_u) + sqr(h.y / m_alpha_v) + sqr(h.z);
  return 1.0f / (kPi * m_alpha_u * m_alpha_v * e * e);
}

float Ggx::lambda(Vec3 w) const {
  const float z2 = w.z * w.z;
  if (!(z2 > 0.0f)) return kInfinity;
  const float t2 = (sqr(m_alpha_u * w.x) + sqr(m_alpha_v * w.y)) / z2;
  return 0.5f * (std::sqrt(1.0f + t2) - 1.0f);
}

Rgb Ggx::fresnel(float c) const {
  const float m = std::clamp(1.0f - c, 0.0f, 1.0f);
  const float m5 = (m * m) * (m * m) * m;
  return m_specular + (Rgb(1.0f) - m_specular) * m5;
}

Vec3 Ggx::sample_visible_normal(Vec3 wo, Vec2 u) const {
  // Stretch to the unit-roughness configuration, sample the projected
  // hemisphere seen from there, unstretch (Heitz 2018, section 4).
  const Vec3 vh = glm::normalize(Vec3(m_alpha_u * wo.x, m_alpha_v * wo.y, wo.z));
  const float len2 = vh.x * vh.x + vh.y * vh.y;
  const Vec3 t1 = len2 > 0.0f ? Vec3(-vh.y, vh.x, 0.0f) / std::sqrt(len2) : Vec3(1.0f, 0.0f, 0.0f);
  const Vec3 t2 = glm::cross(vh, t1);
  const float r = std::sqrt(u.x), phi = kTwoPi * u.y;
  const float p1 = r * std::cos(phi);
  const float s = 0.5f * (1.0f + vh.z);
  const float p2 = (1.0f - s) * safe_sqrt(1.0f - p1 * p1) + s * r * std::sin(phi);
  const Vec3 nh = p1 * t1 + p2 * t2 + safe_sqrt(1.0f - p1 * p1 - p2 * p2) * vh;
  return glm::normalize(Vec3(m_alpha_u * nh.x, m_alpha_v * nh.y, std::max(1e-7f, nh.z)));
}

float Ggx::lobe_probability(Vec3 wo) const {
  if (is_black(m_diffuse)) return 1.0f;
  const Rgb f = fresnel(wo.z);
  const float w_spec = luminance(f), w_diff = luminance(m_diffuse * (Rgb(1.0f) - f));
  const float p = w_spec + w_diff > 0.0f ? w_spec / (w_spec + w_diff) : 0.5f;
  return std::clamp(p, 0.1f, 0.9f);
}

Rgb Ggx::eval_specular(Vec3 wo, Vec3 wi) const {
  if (!same_hemisphere_above(wo, wi)) return Rgb(0.0f);
  const Vec3 h = glm::normalize(wo + wi);
  const float g2 = 1.0f / (1.0f + lambda(wo) + lambda(wi));
  return fresnel(glm::dot(wo, h)) * (distribution(h) * g2 / (4.0f * wo.z * wi.z));
}

Rgb Ggx::eval(Vec3 wo, Vec3 wi) const {
  if (!same_hemisphere_above(wo, wi)) return Rgb(0.0f);
  const Rgb base = m_diffuse * kInvPi * (Rgb(1.0f) - fresnel(wo.z)) * (Rgb(1.0f) - fresnel(wi.z));
  return base + eval_specular(wo, wi);
}

float Ggx::pdf(Vec3 wo, Vec3 wi) const {
  if (!same_hemisphere_above(wo, wi)) return 0.0f;
  const float p_spec = lobe_probability(wo);
  // Visible-normal density of h times the reflection's Jacobian 1 / (4 wo.h).
  const Vec3 h = glm::normalize(wo + wi);
  const float spec = distribution(h) / (4.0f * wo.z * (1.0f + lambda(wo)));
  return p_spec * spec + (1.0f - p_spec) * cosine_hemisphere_pdf(wi);
}

std::optional<BsdfSample> Ggx::sample(Vec3 wo, float u_lobe, Vec2 u) const {
  if (wo.z <= 0.0f) return std::nullopt;
  Vec3 wi;
  if (u_lobe < lobe_probability(wo)) {
    const Vec3 h = sample_visible_normal(wo, u);
    if (glm::dot(wo, h) <= 0.0f) return std::nullopt;
    wi = reflect(wo, h);
  } else {
    wi = square_to_cosine_hemisphere(u);
  }
  return sample_for(wo, wi);
}

}  // namespace radiant
