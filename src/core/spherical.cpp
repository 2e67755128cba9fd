#include <radiant/spherical.h>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>

namespace radiant {

namespace {

constexpr double kPiD = 3.14159265358979323846;

double clamp_unit(double x) { return std::clamp(x, -1.0, 1.0); }

// Solid angle of the axis-aligned rectangle [x0,x1] x [y0,y1] at height
// z0 < 0 seen from the origin: the sum of the interior angles of the
// spherical quadrilateral minus 2 pi (Urena et al. 2013, section 3). Also
// returns the quantities the sampler needs.
struct RectangleAngles {
  double b0, b1, k, solid_angle;
};

RectangleAngles rectangle_angles(double x0, double x1, double y0, double y1, double z0) {
  // The planes through the origin and each edge have the normals
  //   n0 = (0, z0, -y0) / a0,  n1 = (-z0, 0, x1) / a1,
  //   n2 = (0, -z0, y1) / a2,  n3 = (z0, 0, -x0) / a3,
  // a_i their lengths; the interior angles are g_i = acos(-n_i . n_(i+1)),
  // whose dot products reduce to the products below.
  const double z2 = z0 * z0;
  const double a0 = std::sqrt(z2 + y0 * y0), a1 = std::sqrt(z2 + x1 * x1);
  const double a2 = std::sqrt(z2 + y1 * y1), a3 = std::sqrt(z2 + x0 * x0);
  const double g0 = std::acos(clamp_unit(y0 * x1 / (a0 * a1)));
  const double g1 = std::acos(clamp_unit(-x1 * y1 / (a1 * a2)));
  const double g2 = std::acos(clamp_unit(x0 * y1 / (a2 * a3)));
  const double g3 = std::acos(clamp_unit(-x0 * y0 / (a3 * a0)));
  RectangleAngles r;
  r.b0 = -y0 / a0;
  r.b1 = y1 / a2;
  r.k = 2.0 * kPiD - g2 - g3;
  r.solid_angle = std::max(0.0, g0 + g1 - r.k);
  return r;
}

// Van Oosterom and Strackee (1983): tan(omega / 2) = |a.(b x c)| /
// (1 + a.b + b.c + c.a) for unit vectors a, b, c.
double unit_triangle_solid_angle(const Vec3d& a, const Vec3d& b, const Vec3d& c) {
  const double triple = std::abs(glm::dot(a, glm::cross(b, c)));
  const double denom = 1.0 + glm::dot(a, b) + glm::dot(b, c) + glm::dot(c, a);
  return 2.0 * std::atan2(triple, denom);
}

// The part of v orthogonal to the unit vector n, normalised (zero if none).
Vec3d orthonormal_part(const Vec3d& v, const Vec3d& n) {
  const Vec3d t = v - glm::dot(v, n) * n;
  const double len = glm::length(t);
  return len > 0.0 ? t / len : Vec3d(0.0);
}

}  // namespace

// ---------------------------------------------------------------------------
// Spherical rectangle (Urena, Fajardo and King 2013).

SphericalRectangle::SphericalRectangle(Vec3 origin, Vec3 corner, Vec3 ex, Vec3 ey) {
  m_origin = Vec3d(origin);
  const Vec3d exd(ex), eyd(ey);
  const double ex_len = glm::length(exd), ey_len = glm::length(eyd);
  if (!(ex_len > 0.0) || !(ey_len > 0.0)) return;
  m_x = exd / ex_len;
  m_y = eyd / ey_len;
  m_z = glm::cross(m_x, m_y);
  // The local frame: origin at the viewpoint, the rectangle at z = z0 < 0.
  const Vec3d d = Vec3d(corner) - m_origin;
  m_x0 = glm::dot(d, m_x);
  m_y0 = glm::dot(d, m_y);
  m_z0 = glm::dot(d, m_z);
  if (m_z0 > 0.0) {
    m_z0 = -m_z0;
    m_z = -m_z;
  }
  m_x1 = m_x0 + ex_len;
  m_y1 = m_y0 + ey_len;
  if (!(m_z0 < 0.0)) return;  // the viewpoint lies in the rectangle's plane
  const RectangleAngles r = rectangle_angles(m_x0, m_x1, m_y0, m_y1, m_z0);
  m_b0 = r.b0;
  m_b1 = r.b1;
  m_k = r.k;
  m_solid_angle = r.solid_angle;
}

Vec3 SphericalRectangle::sample(Vec2 u) const {
  // x: invert the solid angle of the sub-rectangle [x0, xu] x [y0, y1].
  const double au = double(u.x) * m_solid_angle + m_k;
  const double fu = (std::cos(au) * m_b0 - m_b1) / std::sin(au);
  double cu = std::copysign(1.0, fu) / std::sqrt(fu * fu + m_b0 * m_b0);
  cu = clamp_unit(cu);
  double xu = -(cu * m_z0) / std::max(std::sqrt(1.0 - cu * cu), 1e-300);
  xu = std::clamp(xu, m_x0, m_x1);
  // y: uniform in the sine of the elevation above the line y = 0.
  const double d = std::sqrt(xu * xu + m_z0 * m_z0);
  const double h0 = m_y0 / std::sqrt(d * d + m_y0 * m_y0);
  const double h1 = m_y1 / std::sqrt(d * d + m_y1 * m_y1);
  const double hv = h0 + double(u.y) * (h1 - h0);
  const double hv2 = hv * hv;
  double yv = hv2 < 1.0 - 1e-14 ? hv * d / std::sqrt(1.0 - hv2) : m_y1;
  yv = std::clamp(yv, m_y0, m_y1);
  return Vec3(m_origin + xu * m_x + yv * m_y + m_z0 * m_z);
}

Vec2 SphericalRectangle::invert(Vec3 p) const {
  const Vec3d d = Vec3d(p) - m_origin;
  const double xu = std::clamp(glm::dot(d, m_x), m_x0, m_x1);
  const double yv = std::clamp(glm::dot(d, m_y), m_y0, m_y1);
  // u.x is the fraction of the solid angle left of xu.
  double ux = 0.0;
  if (xu > m_x0 && m_solid_angle > 0.0) {
    ux = rectangle_angles(m_x0, xu, m_y0, m_y1, m_z0).solid_angle / m_solid_angle;
  }
  const double dd = std::sqrt(xu * xu + m_z0 * m_z0);
  const double h0 = m_y0 / std::sqrt(dd * dd + m_y0 * m_y0);
  const double h1 = m_y1 / std::sqrt(dd * dd + m_y1 * m_y1);
  const double hv = yv / std::sqrt(dd * dd + yv * yv);
  const double uy = h1 > h0 ? (hv - h0) / (h1 - h0) : 0.0;
  return {float(std::clamp(ux, 0.0, 1.0)), float(std::clamp(uy, 0.0, 1.0))};
}

// ---------------------------------------------------------------------------
// Spherical triangle (Arvo 1995).

SphericalTriangle::SphericalTriangle(Vec3 a, Vec3 b, Vec3 c) : SphericalTriangle(Vec3d(a), Vec3d(b), Vec3d(c)) {}

SphericalTriangle::SphericalTriangle(const Vec3d& a, const Vec3d& b, const Vec3d& c)
    : m_a(glm::normalize(a)), m_b(glm::normalize(b)), m_c(glm::normalize(c)) {
  m_solid_angle = unit_triangle_solid_angle(m_a, m_b, m_c);
  // Interior angle at a, between the great circles a-b and a-c.
  const Vec3d tb = m_b - glm::dot(m_a, m_b) * m_a;
  const Vec3d tc = m_c - glm::dot(m_a, m_c) * m_a;
  m_alpha = std::atan2(glm::length(glm::cross(tb, tc)), glm::dot(tb, tc));
}

SphericalTriangle SphericalTriangle::from_points(Vec3 origin, Vec3 p0, Vec3 p1, Vec3 p2) {
  const Vec3d o(origin);
  return SphericalTriangle(Vec3d(p0) - o, Vec3d(p1) - o, Vec3d(p2) - o);
}

Vec3 SphericalTriangle::sample(Vec2 u) const {
  // Choose the sub-triangle a-b-c_hat of area u.x * solid_angle: c_hat on
  // the arc a-c.
  const double area = double(u.x) * m_solid_angle;
  const double s = std::sin(area - m_alpha), t = std::cos(area - m_alpha);
  const double ca = std::cos(m_alpha), sa = std::sin(m_alpha);
  const double cos_c = glm::dot(m_a, m_b);
  const double uu = t - ca;
  const double vv = s + sa * cos_c;
  const double denom = (vv * s + uu * t) * sa;
  double q = denom != 0.0 ? ((vv * t - uu * s) * ca - vv) / denom : 1.0;
  q = clamp_unit(q);
  const Vec3d c_hat = q * m_a + std::sqrt(std::max(0.0, 1.0 - q * q)) * orthonormal_part(m_c, m_a);
  // Then a point on the arc b-c_hat, uniform in 1 - cos from b.
  const double z = 1.0 - double(u.y) * (1.0 - glm::dot(c_hat, m_b));
  const Vec3d w = z * m_b + std::sqrt(std::max(0.0, 1.0 - z * z)) * orthonormal_part(c_hat, m_b);
  return Vec3(glm::normalize(w));
}

Vec2 SphericalTriangle::invert(Vec3 w_in) const {
  const Vec3d w = glm::normalize(Vec3d(w_in));
  // c_hat: where the great circle through b and w meets the arc a-c.
  Vec3d c_hat = glm::cross(glm::cross(m_b, w), glm::cross(m_a, m_c));
  const double len = glm::length(c_hat);
  if (!(len > 0.0)) return {0.0f, 0.0f};
  c_hat /= len;
  if (glm::dot(c_hat, m_a + m_c) < 0.0) c_hat = -c_hat;
  const double ux = m_solid_angle > 0.0 ? unit_triangle_solid_angle(m_a, m_b, c_hat) / m_solid_angle : 0.0;
  const double denom = 1.0 - glm::dot(c_hat, m_b);
  const double uy = denom > 0.0 ? (1.0 - glm::dot(w, m_b)) / denom : 0.0;
  return {float(std::clamp(ux, 0.0, 1.0)), float(std::clamp(uy, 0.0, 1.0))};
}

double triangle_solid_angle(Vec3 origin, Vec3 p0, Vec3 p1, Vec3 p2) {
  const Vec3d o(origin);
  return unit_triangle_solid_angle(glm::normalize(Vec3d(p0) - o), glm::normalize(Vec3d(p1) - o),
                                   glm::normalize(Vec3d(p2) - o));
}

}  // namespace radiant
