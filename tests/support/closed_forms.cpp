#include "support/closed_forms.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>

namespace radiant::test {

double sphere_irradiance(double L, double R, double d, double theta) {
  const double s = std::asin(R / d);
  const double half_pi = M_PI / 2.0;
  if (theta <= half_pi - s) return M_PI * L * std::sin(s) * std::sin(s) * std::cos(theta);
  if (theta >= half_pi + s) return 0.0;
  // Snyder 1996: x = cot s, y = -x cot theta, t = sin theta sqrt(1 - y^2).
  const double x = 1.0 / std::tan(s);
  const double y = -x / std::tan(theta);
  const double t = std::sin(theta) * std::sqrt(std::max(0.0, 1.0 - y * y));
  const double sin2 = std::sin(s) * std::sin(s);
  return L * ((std::cos(theta) * std::acos(std::clamp(y, -1.0, 1.0)) - x * t) * sin2 + std::atan(t / x));
}

std::vector<DVec3> clip_polygon_to_horizon(const std::vector<DVec3>& polygon, DVec3 x, DVec3 n) {
  std::vector<DVec3> out;
  const size_t m = polygon.size();
  for (size_t i = 0; i < m; ++i) {
    const DVec3 a = polygon[i], b = polygon[(i + 1) % m];
    const double da = glm::dot(n, a - x), db = glm::dot(n, b - x);
    if (da >= 0.0) out.push_back(a);
    if ((da >= 0.0) != (db >= 0.0)) out.push_back(a + (b - a) * (da / (da - db)));
  }
  return out;
}

double polygon_irradiance(double L, const std::vector<DVec3>& polygon, DVec3 x, DVec3 n) {
  const std::vector<DVec3> p = clip_polygon_to_horizon(polygon, x, n);
  if (p.size() < 3) return 0.0;
  double sum = 0.0;
  for (size_t i = 0; i < p.size(); ++i) {
    const DVec3 a = glm::normalize(p[i] - x), b = glm::normalize(p[(i + 1) % p.size()] - x);
    const DVec3 c = glm::cross(a, b);
    const double len = glm::length(c);
    if (len < 1e-300) continue;
    const double theta = std::atan2(len, glm::dot(a, b));
    sum += theta * glm::dot(n, c / len);
  }
  return 0.5 * L * std::abs(sum);
}

double normalized_phong_albedo(int p, double theta) {
  const double c = std::cos(theta), s = std::sin(theta);
  // Wallis-type integrals W_m = int_0^pi sin^m, up to m = p.
  std::vector<double> W(p + 1);
  W[0] = M_PI;
  if (p >= 1) W[1] = 2.0;
  for (int m = 2; m <= p; ++m) W[m] = double(m - 1) / m * W[m - 2];
  // Lune integrals M_m of (r.u)^m over {n.u > 0, r.u > 0}, up to m = p - 1.
  std::vector<double> M(std::max(p, 2));
  M[0] = 2.0 * (M_PI - theta);
  M[1] = M_PI * (1.0 + c) / 2.0;
  for (int m = 2; m < p; ++m) M[m] = ((m - 1) * M[m - 2] + c * std::pow(s, m - 1) * W[m - 1]) / (m + 1);
  return (p * c * M[p - 1] + std::pow(s, p) * W[p]) / (2.0 * M_PI);
}

double upper_half_environment_irradiance(double L, double theta) { return M_PI * L * (1.0 + std::cos(theta)) / 2.0; }

}  // namespace radiant::test
