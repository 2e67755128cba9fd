#include "lights/environment_sh.h"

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
