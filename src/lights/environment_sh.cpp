#include "lights/environment_sh.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace radiant {

namespace {

constexpr double kPiD = std::numbers::pi;
const double kY0 = 0.5 / std::sqrt(kPiD);
const double kY1 = std::sqrt(3.0 / (4.0 * kPiD));
const double kY2 = std::sqrt(15.0 / (4.0 * kPiD));
const double kY20 = std::sqrt(5.0 / (16.0 * kPiD));
const double kY22 = std::sqrt(15.0 / (16.0 * kPiD));

// The band l of basis function i.
constexpr int band(int i) { return i == 0 ? 0 : (i < 4 ? 1 : 2); }

// Integrals over theta in [t0, t1] of the theta factors of the monomials,
// the Jacobian sin(theta) included: with w = (s sin(phi), c, -s cos(phi)),
// s = sin(theta), c = cos(theta).
struct ThetaIntegrals {
  double one, s, c, ss, sc, cc;  // of s, s^2, s c, s^3, s^2 c, c^2 s
};
ThetaIntegrals theta_integrals(double t0, double t1) {
  const double c0 = std::cos(t0), c1 = std::cos(t1), s0 = std::sin(t0), s1 = std::sin(t1);
  return {c0 - c1,
          (t1 - t0) / 2.0 - (std::sin(2.0 * t1) - std::sin(2.0 * t0)) / 4.0,
          (s1 * s1 - s0 * s0) / 2.0,
          (c0 - c0 * c0 * c0 / 3.0) - (c1 - c1 * c1 * c1 / 3.0),
          (s1 * s1 * s1 - s0 * s0 * s0) / 3.0,
          (c0 * c0 * c0 - c1 * c1 * c1) / 3.0};
}

// Integrals over phi in [p0, p1] of 1, sin, cos, sin^2, cos^2, sin cos.
struct PhiIntegrals {
  double one, s, c, ss, cc, sc;
};
PhiIntegrals phi_integrals(double p0, double p1) {
  const double s0 = std::sin(p0), s1 = std::sin(p1);
  const double half = (p1 - p0) / 2.0, wobble = (std::sin(2.0 * p1) - std::sin(2.0 * p0)) / 4.0;
  return {p1 - p0, std::cos(p0) - std::cos(p1), s1 - s0, half - wobble, half + wobble, (s1 * s1 - s0 * s0) / 2.0};
}

// The integral of each basis function over one texel's cell.
std::array<double, EnvironmentSh::kCount> cell_integrals(const ThetaIntegrals& t, const PhiIntegrals& p) {
  const double x = t.s * p.s, y = t.c * p.one, z = -t.s * p.c;
  const double xy = t.sc * p.s, yz = -t.sc * p.c, xz = -t.ss * p.sc;
  const double xx = t.ss * p.ss, yy = t.cc * p.one, zz = t.ss * p.cc;
  const double area = t.one * p.one;
  return {kY0 * area, kY1 * y, kY1 * z, kY1 * x, kY2 * xy, kY2 * yz, kY20 * (3.0 * zz - area), kY2 * xz,
          kY22 * (xx - yy)};
}

}  // namespace

EnvironmentSh EnvironmentSh::project(int width, int height, std::span<const Rgb> texels) {
  // Per row and per column factors, then one product per texel and basis
  // function: c_i = sum over texels of L_texel int_cell Y_i.
  std::vector<PhiIntegrals> columns(static_cast<size_t>(width));
  for (int x = 0; x < width; ++x)
    columns[size_t(x)] = phi_integrals(2.0 * kPiD * x / width, 2.0 * kPiD * (x + 1) / width);
  Coefficients c{};
  for (int y = 0; y < height; ++y) {
    const ThetaIntegrals t = theta_integrals(kPiD * y / height, kPiD * (y + 1) / height);
    for (int x = 0; x < width; ++x) {
      const Vec3d l(texels[size_t(y) * size_t(width) + size_t(x)]);
      const auto cell = cell_integrals(t, columns[size_t(x)]);
      for (int i = 0; i < kCount; ++i) c[size_t(i)] += cell[size_t(i)] * l;
    }
  }
  return EnvironmentSh(c);
}

std::array<double, EnvironmentSh::kCount> EnvironmentSh::basis(Vec3d w) {
  return {kY0,
          kY1 * w.y,
          kY1 * w.z,
          kY1 * w.x,
          kY2 * w.x * w.y,
          kY2 * w.y * w.z,
          kY20 * (3.0 * w.z * w.z - 1.0),
          kY2 * w.x * w.z,
          kY22 * (w.x * w.x - w.y * w.y)};
}

Vec3d EnvironmentSh::radiance(Vec3d w) const {
  const auto y = basis(w);
  Vec3d sum(0.0);
  for (int i = 0; i < kCount; ++i) sum += y[size_t(i)] * m_c[size_t(i)];
  return sum;
}

Vec3d EnvironmentSh::irradiance(Vec3d n) const {
  const auto y = basis(n);
  Vec3d sum(0.0);
  for (int i = 0; i < kCount; ++i) sum += kBand[size_t(band(i))] * y[size_t(i)] * m_c[size_t(i)];
  return sum;
}

}  // namespace radiant

namespace radiant {

namespace {

Vec3d cell_centre(int x, int y, int width, int height) {
  const double theta = kPiD * (y + 0.5) / height, phi = 2.0 * kPiD * (x + 0.5) / width;
  return {std::sin(theta) * std::sin(phi), std::cos(theta), -std::sin(theta) * std::cos(phi)};
}

}  // namespace

EnvironmentControl::EnvironmentControl(int width, int height, std::span<const Rgb> texels, float bright_ratio,
                                       double cluster_angle, int max_clusters)
    : m_cluster_of(texels.size(), -1) {
  // The mean luminance over the sphere, and the bright texels, brightest first.
  double mean = 0.0;
  for (int y = 0; y < height; ++y) {
    const double solid_angle = theta_integrals(kPiD * y / height, kPiD * (y + 1) / height).one * 2.0 * kPiD / width;
    for (int x = 0; x < width; ++x) mean += double(luminance(texels[size_t(y) * size_t(width) + size_t(x)])) * solid_angle;
  }
  mean /= 4.0 * kPiD;
  std::vector<size_t> bright;
  for (size_t i = 0; i < texels.size(); ++i) {
    const double l = luminance(texels[i]);
    if (l > 0.0 && l >= double(bright_ratio) * mean) bright.push_back(i);
  }
  std::stable_sort(bright.begin(), bright.end(),
                   [&](size_t a, size_t b) { return luminance(texels[a]) > luminance(texels[b]); });

  // Each joins the first cluster whose axis is within cluster_angle, or
  // starts one; its cell's first moment and its extent go to the cluster.
  const double cos_join = std::cos(cluster_angle);
  const double cell_radius = kPiD / height / 2.0 + kPiD / width;  // >= centre-to-corner angle
  std::vector<double> radius;
  for (const size_t i : bright) {
    const int x = int(i % size_t(width)), y = int(i / size_t(width));
    const Vec3d centre = cell_centre(x, y, width, height);
    size_t c = 0;
    while (c < m_clusters.size() && glm::dot(m_clusters[c].axis, centre) < cos_join) ++c;
    if (c == m_clusters.size()) {
      if (int(c) == max_clusters) continue;  // stays in the rest
      m_clusters.push_back(Cluster{.axis = centre});
      radius.push_back(0.0);
    }
    const ThetaIntegrals t = theta_integrals(kPiD * y / height, kPiD * (y + 1) / height);
    const PhiIntegrals p = phi_integrals(2.0 * kPiD * x / width, 2.0 * kPiD * (x + 1) / width);
    const Vec3d first_moment(t.s * p.s, t.c * p.one, -t.s * p.c);  // int_cell w dw
    for (int k = 0; k < 3; ++k) m_clusters[c].moment[size_t(k)] += double(texels[i][k]) * first_moment;
    const double angle = std::acos(std::clamp(glm::dot(m_clusters[c].axis, centre), -1.0, 1.0));
    radius[c] = std::max(radius[c], angle + cell_radius);
    m_cluster_of[i] = int(c);
    ++m_bright;
  }
  for (size_t c = 0; c < m_clusters.size(); ++c)
    m_clusters[c].sin_radius = radius[c] >= kPiD / 2.0 ? 1.0 : std::sin(radius[c]);

  // The rest: the map without the clustered texels.
  std::vector<Rgb> rest(texels.begin(), texels.end());
  for (size_t i = 0; i < rest.size(); ++i)
    if (m_cluster_of[i] >= 0) rest[i] = Rgb(0.0f);
  m_rest = EnvironmentSh::project(width, height, rest);
}

int EnvironmentControl::cluster_above(size_t texel, Vec3d n) const {
  const int c = texel < m_cluster_of.size() ? m_cluster_of[texel] : -1;
  return c >= 0 && above(size_t(c), n) ? c : -1;
}

Vec3d EnvironmentControl::irradiance(size_t c, Vec3d n) const {
  const auto& m = m_clusters[c].moment;
  return {glm::dot(n, m[0]), glm::dot(n, m[1]), glm::dot(n, m[2])};
}

}  // namespace radiant
