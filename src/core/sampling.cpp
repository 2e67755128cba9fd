#include <radiant/sampling.h>

#include <algorithm>
#include <numeric>

namespace radiant {

Vec3 square_to_uniform_hemisphere(Vec2 u) {
  const float z = u.x;
  const float r = safe_sqrt(1.0f - z * z);
  const float phi = kTwoPi * u.y;
  return {r * std::cos(phi), r * std::sin(phi), z};
}

float uniform_hemisphere_pdf(Vec3 w) { return w.z >= 0.0f ? kInvTwoPi : 0.0f; }

static float wrapped_phi01(Vec3 w) {
  float phi = std::atan2(w.y, w.x) * kInvTwoPi;
  if (phi < 0.0f) phi += 1.0f;
  return std::min(phi, kOneMinusEpsilon);
}

Vec2 uniform_hemisphere_to_square(Vec3 w) { return {w.z, wrapped_phi01(w)}; }

Vec3 square_to_uniform_sphere(Vec2 u) {
  const float z = 1.0f - 2.0f * u.x;
  const float r = safe_sqrt(1.0f - z * z);
  const float phi = kTwoPi * u.y;
  return {r * std::cos(phi), r * std::sin(phi), z};
}

float uniform_sphere_pdf() { return kInvFourPi; }

Vec2 uniform_sphere_to_square(Vec3 w) { return {(1.0f - w.z) * 0.5f, wrapped_phi01(w)}; }

Vec2 square_to_concentric_disk(Vec2 u) {
  const Vec2 o = 2.0f * u - Vec2(1.0f);
  if (o.x == 0.0f && o.y == 0.0f) return {0.0f, 0.0f};
  float r, theta;
  if (std::abs(o.x) > std::abs(o.y)) {
    r = o.x;
    theta = (kPi / 4.0f) * (o.y / o.x);
  } else {
    r = o.y;
    theta = kPi / 2.0f - (kPi / 4.0f) * (o.x / o.y);
  }
  return {r * std::cos(theta), r * std::sin(theta)};
}

Vec3 square_to_cosine_hemisphere(Vec2 u) {
  // Inverse-transform form (r = sqrt(u.x), phi = 2 pi u.y): it has a simple
  // inverse, which the round-trip tests use.
  const float r = std::sqrt(u.x);
  const float phi = kTwoPi * u.y;
  return {r * std::cos(phi), r * std::sin(phi), safe_sqrt(1.0f - u.x)};
}

float cosine_hemisphere_pdf(Vec3 w) { return w.z > 0.0f ? w.z * kInvPi : 0.0f; }

Vec2 cosine_hemisphere_to_square(Vec3 w) { return {w.x * w.x + w.y * w.y, wrapped_phi01(w)}; }

Vec3 square_to_uniform_cone(Vec2 u, float one_minus_cos) {
  // 1 - cos(theta) = u.x * one_minus_cos, and sin^2 = (1-cos)(1+cos) keeps
  // tiny cones exact.
  const float omc = u.x * one_minus_cos;
  const float cos_theta = 1.0f - omc;
  const float sin_theta = safe_sqrt(omc * (2.0f - omc));
  const float phi = kTwoPi * u.y;
  return {sin_theta * std::cos(phi), sin_theta * std::sin(phi), cos_theta};
}

float uniform_cone_pdf(float one_minus_cos) { return 1.0f / (kTwoPi * one_minus_cos); }

Vec2 uniform_cone_to_square(Vec3 w, float one_minus_cos) {
  // 1 - cos(theta) from sin^2 / (1 + cos), accurate near the axis.
  const float sin2 = w.x * w.x + w.y * w.y;
  const float omc = sin2 / (1.0f + w.z);
  return {std::min(omc / one_minus_cos, kOneMinusEpsilon), wrapped_phi01(w)};
}

float one_minus_cos_theta(Vec3 w) {
  if (!(w.z > 0.0f)) return 1.0f - w.z;
  return std::min((w.x * w.x + w.y * w.y) / (1.0f + w.z), 1.0f);
}

float pow_one_minus(float x, float exponent) {
  if (!(x < 1.0f)) return 0.0f;
  if (exponent == 0.0f) return 1.0f;
  return std::exp(exponent * std::log1p(-std::max(x, 0.0f)));
}

Vec3 square_to_power_cosine(Vec2 u, float exponent) {
  // 1 - cos(theta) = 1 - u^(1/(n+1)) = -expm1(ln(u) / (n+1)): near 1 for a
  // sharp lobe, where cos(theta) itself would round to a few float values.
  const float omc = std::min(-std::expm1(std::log(u.x) / (exponent + 1.0f)), 1.0f);
  const float cos_theta = 1.0f - omc;
  const float sin_theta = safe_sqrt(omc * (2.0f - omc));
  const float phi = kTwoPi * u.y;
  return {sin_theta * std::cos(phi), sin_theta * std::sin(phi), cos_theta};
}

float power_cosine_pdf(Vec3 w, float exponent) {
  if (w.z <= 0.0f) return 0.0f;
  return (exponent + 1.0f) * kInvTwoPi * pow_one_minus(one_minus_cos_theta(w), exponent);
}

Vec2 power_cosine_to_square(Vec3 w, float exponent) {
  if (w.z <= 0.0f) return {0.0f, wrapped_phi01(w)};
  return {std::min(pow_one_minus(one_minus_cos_theta(w), exponent + 1.0f), kOneMinusEpsilon), wrapped_phi01(w)};
}

Vec2 square_to_uniform_triangle(Vec2 u) {
  const float su = std::sqrt(u.x);
  return {1.0f - su, u.y * su};
}

Vec2 uniform_triangle_to_square(Vec2 b) {
  const float su = 1.0f - b.x;
  return {su * su, su > 0.0f ? b.y / su : 0.0f};
}

// ---------------------------------------------------------------------------

Distribution1D::Distribution1D(std::span<const float> weights)
    : m_func(weights.begin(), weights.end()), m_cdf(weights.size() + 1, 0.0) {
  const size_t n = m_func.size();
  for (size_t i = 0; i < n; ++i) m_cdf[i + 1] = m_cdf[i] + std::max(0.0, double(m_func[i])) / double(n);
  m_integral = m_cdf[n];
  if (m_integral <= 0.0) {
    // Nothing to prefer: sample uniformly.
    for (size_t i = 0; i < n; ++i) m_cdf[i + 1] = double(i + 1) / double(n);
    std::fill(m_func.begin(), m_func.end(), 1.0f);
    m_integral = 0.0;
  } else {
    for (size_t i = 1; i <= n; ++i) m_cdf[i] /= m_integral;
  }
  m_cdf[n] = 1.0;
}

static int find_interval(const std::vector<double>& cdf, double u) {
  // The last index i with cdf[i] <= u, within [0, n - 1].
  const auto it = std::upper_bound(cdf.begin(), cdf.end(), u);
  const int i = static_cast<int>(it - cdf.begin()) - 1;
  return std::clamp(i, 0, static_cast<int>(cdf.size()) - 2);
}

float Distribution1D::probability(int bin) const {
  return static_cast<float>(m_cdf[bin + 1] - m_cdf[bin]);
}

float Distribution1D::sample_continuous(float u, float* pdf, int* bin) const {
  int i = find_interval(m_cdf, u);
  // Skip zero-width bins that upper_bound can land on at their edges.
  while (m_cdf[i + 1] - m_cdf[i] <= 0.0 && i + 1 < size()) ++i;
  const double width = m_cdf[i + 1] - m_cdf[i];
  double du = (double(u) - m_cdf[i]) / width;
  du = std::clamp(du, 0.0, 1.0);
  if (pdf) *pdf = static_cast<float>(width * size());
  if (bin) *bin = i;
  return std::min(static_cast<float>((i + du) / size()), kOneMinusEpsilon);
}

int Distribution1D::sample_discrete(float u, float* prob, float* u_remapped) const {
  int i = find_interval(m_cdf, u);
  while (m_cdf[i + 1] - m_cdf[i] <= 0.0 && i + 1 < size()) ++i;
  const double width = m_cdf[i + 1] - m_cdf[i];
  if (prob) *prob = static_cast<float>(width);
  if (u_remapped) {
    *u_remapped = std::min(static_cast<float>(std::clamp((double(u) - m_cdf[i]) / width, 0.0, 1.0)),
                           kOneMinusEpsilon);
  }
  return i;
}

float Distribution1D::pdf_continuous(float x) const {
  const int i = std::clamp(static_cast<int>(x * size()), 0, size() - 1);
  return probability(i) * size();
}

Distribution2D::Distribution2D(std::span<const float> weights, int width, int height) {
  std::vector<float> row_integrals(height);
  m_conditional.reserve(height);
  for (int y = 0; y < height; ++y) {
    m_conditional.emplace_back(weights.subspan(size_t(y) * width, width));
    row_integrals[y] = static_cast<float>(m_conditional.back().integral());
  }
  m_marginal = Distribution1D(row_integrals);
}

Vec2 Distribution2D::sample(Vec2 u, float* pdf) const {
  float pdf_v, pdf_u;
  int row;
  const float v = m_marginal.sample_continuous(u.y, &pdf_v, &row);
  const float x = m_conditional[row].sample_continuous(u.x, &pdf_u, nullptr);
  if (pdf) *pdf = pdf_u * pdf_v;
  return {x, v};
}

float Distribution2D::pdf(Vec2 uv) const {
  const int h = m_marginal.size();
  const int row = std::clamp(static_cast<int>(uv.y * h), 0, h - 1);
  return m_marginal.pdf_continuous(uv.y) * m_conditional[row].pdf_continuous(uv.x);
}

}  // namespace radiant
