// The spherical rectangle in float (SphericalRectangleF, spherical.h): Urena,
// Fajardo and King 2013 ("An Area-Preserving Parametrization for Spherical
// Rectangles"), rewritten so that no step subtracts two angles of order one.
// The map is a template on the scalar type: float for the usual case, double
// for solid angles below kMinFloatRectangleSolidAngle.
#include <radiant/spherical.h>

#include "core/float_quotient.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <type_traits>

namespace radiant {

namespace {

// The rectangle [x0, x0 + w] x [y0, y0 + l] at height z0 = -h < 0 in the
// local frame of the viewpoint, and what the map needs of it.
template <typename T>
struct RectangleSetup {
  T x0, x1, y0, y1, h;
  T w, l;  // x1 - x0 and y1 - y0 as given (not as rounded differences)
  T ra, rd;  // distances to the corners (x0, y0) and (x0, y1)
  T solid_angle;
  T cos_k, sin_k;  // k = 2 pi - g2 - g3, the interior angles on the x0 edge
  T b0, b1;        // the z of the normals of the planes through y0 and y1
  T h_over_a0;     // h / sqrt(h^2 + y0^2), so that 1 - b0^2 = (h / a0)^2
};

// y1 rA - y0 rD for rA = sqrt(q2 + y0^2), rD = sqrt(q2 + y1^2), l = y1 - y0:
// where y0 and y1 have one sign, as q2 l (y1 + y0) / (y1 rA + y0 rD), which
// does not cancel.
template <typename T>
T edge_sine_term(T y0, T y1, T l, T q2, T ra, T rd) {
  if (y0 * y1 > T(0)) return q2 * l * (y1 + y0) / (y1 * ra + y0 * rd);
  return y1 * ra - y0 * rd;
}

template <typename T>
RectangleSetup<T> make_setup(T x0, T y0, T h, T w, T l) {
  RectangleSetup<T> r{};
  r.x0 = x0;
  r.x1 = x0 + w;
  r.y0 = y0;
  r.y1 = y0 + l;
  r.h = h;
  r.w = w;
  r.l = l;
  const T h2 = h * h, x0_2 = x0 * x0;
  r.ra = std::sqrt(x0_2 + y0 * y0 + h2);
  r.rd = std::sqrt(x0_2 + r.y1 * r.y1 + h2);
  return r;
}

// Solid angle: the triangles ABC plus ACD of the corners A (x0, y0),
// B (x1, y0), C (x1, y1), D (x0, y1) by Van Oosterom and Strackee (1983),
// tan(Omega / 2) = |a.(b x c)| / (|a||b||c| + (a.b)|c| + (b.c)|a| + (c.a)|b|);
// both triple products are h w l exactly (b - a and c - a are edges). The
// two half angles are added as the argument of (d1 + i t)(d2 + i t): one
// atan2, in (0, pi) since Omega < 2 pi.
template <typename T>
T setup_solid_angle(const RectangleSetup<T>& r) {
  const T x0 = r.x0, x1 = r.x1, y0 = r.y0, y1 = r.y1, h2 = r.h * r.h, ra = r.ra, rd = r.rd;
  const T rb = std::sqrt(x1 * x1 + y0 * y0 + h2), rc = std::sqrt(x1 * x1 + y1 * y1 + h2);
  const T triple = r.h * r.w * r.l;
  const T ab = x0 * x1 + y0 * y0 + h2, bc = x1 * x1 + y0 * y1 + h2, ca = x0 * x1 + y0 * y1 + h2;
  const T cd = x0 * x1 + y1 * y1 + h2, da = x0 * x0 + y0 * y1 + h2;
  const T d1 = ra * rb * rc + ab * rc + bc * ra + ca * rb;
  const T d2 = ra * rc * rd + ca * rd + cd * ra + da * rc;
  return std::max(T(0), T(2) * std::atan2(triple * (d1 + d2), d1 * d2 - triple * triple));
}

// What the map needs besides the solid angle. The interior angles g2 (at D)
// and g3 (at A) between the planes through the origin and the edges have
// cos g2 = x0 y1 / (a2 a3), sin g2 = h rD / (a2 a3), cos g3 = -x0 y0 /
// (a3 a0), sin g3 = h rA / (a3 a0), with a0 = |(y0, h)|, a2 = |(y1, h)|,
// a3 = |(x0, h)|; then cos k = cos(g2 + g3) and sin k = -sin(g2 + g3) by
// angle addition, each term bounded by a0 a2 a3^2 (no loss of accuracy).
template <typename T>
void add_sampling(RectangleSetup<T>& r) {
  const T x0 = r.x0, y0 = r.y0, y1 = r.y1, h = r.h, h2 = h * h, ra = r.ra, rd = r.rd;
  const T a0 = std::sqrt(h2 + y0 * y0), a2 = std::sqrt(h2 + y1 * y1), a3_2 = h2 + x0 * x0;
  const T inv = T(1) / (a0 * a2 * a3_2);
  r.cos_k = -(x0 * x0 * y0 * y1 + h2 * ra * rd) * inv;
  r.sin_k = -h * x0 * edge_sine_term(y0, y1, r.l, a3_2, ra, rd) * inv;
  r.b0 = -y0 / a0;
  r.b1 = y1 / a2;
  r.h_over_a0 = h / a0;
}

// The float map's accuracy threshold on the bound below: tolerance 2^24
// (exact, a power-of-two scaling), so that bound 2^-24 <= tolerance is
// bound <= kBoundLimit.
constexpr float kBoundLimit = kFloatSampleTolerance * 0x1p24f;

// The local point (x, y) the square point u maps to. Returns whether (for
// the float map) a first-order bound on its rounding error, as a fraction
// of the rectangle's extents in units of 2^-24, is within
// kFloatSampleTolerance (else the float path falls back to double): the
// cancellations are in f's numerator, in f^2 - (h / a0)^2 and in the
// interpolated sine hv near +-1.
template <typename T>
bool sample_local(const RectangleSetup<T>& r, T ux, T uy, T* x_out, T* y_out) {
  // x: the sub-rectangle [x0, x] x [y0, y1] has solid angle u.x Omega, i.e.
  // g0 + g1 = k + delta there: cos and sin of k + delta by angle addition.
  const T delta = ux * r.solid_angle;
  const T cd = std::cos(delta), sd = std::sin(delta);
  const T cos_au = r.cos_k * cd - r.sin_k * sd, sin_au = r.sin_k * cd + r.cos_k * sd;
  const T num = cos_au * r.b0 - r.b1, f = num / sin_au;
  // x = sign(f) h / sqrt(f^2 + b0^2 - 1), and 1 - b0^2 = (h / a0)^2.
  const T q = f * f - r.h_over_a0 * r.h_over_a0;
  const T inf = std::numeric_limits<T>::infinity();
  T x = std::isnan(f) ? T(0) : std::copysign(q > T(0) ? r.h / std::sqrt(q) : inf, f);
  x = std::clamp(x, r.x0, r.x1);
  // y: uniform in the sine of the elevation above the line y = 0.
  const T d2 = x * x + r.h * r.h, d = std::sqrt(d2);
  const T h0 = r.y0 / std::sqrt(d2 + r.y0 * r.y0), h1 = r.y1 / std::sqrt(d2 + r.y1 * r.y1);
  const T hv = h0 + uy * (h1 - h0);
  const T den = (T(1) - hv) * (T(1) + hv), root = std::sqrt(den);
  const T y = den > T(0) ? hv * d / root : (hv > T(0) ? r.y1 : r.y0);
  *x_out = x;
  *y_out = std::clamp(y, r.y0, r.y1);
  if constexpr (std::is_same_v<T, float>) {
    const T rel_f = T(2) * (std::abs(r.b0) + std::abs(r.b1)) / std::abs(num) + T(1) / std::abs(sin_au);
    const T err_x = (rel_f * f * f / q + T(1)) * std::abs(x);
    const T err_y =
        T(2) * (std::abs(h0) + std::abs(h1)) * d / (den * root) + std::abs(y * x) / d2 * err_x + std::abs(y);
    // max(err_x / w, err_y / l) 2^-24 <= tolerance, NaN rejected, as
    // std::max orders it: a NaN err_x / w fails, a NaN err_y / l is
    // passed over (max returns its first argument). w and l are positive
    // unless they underflowed; then the quotients are formed.
    const bool x_within = r.w > T(0) ? float_quotient_at_most(err_x, r.w, kBoundLimit) : err_x / r.w <= kBoundLimit;
    const bool y_beyond = r.l > T(0) ? err_y == err_y && !float_quotient_at_most(err_y, r.l, kBoundLimit)
                                     : err_y / r.l > kBoundLimit;
    return q > T(0) && den > T(0) && x_within && !y_beyond;
  } else {
    return true;
  }
}

// The double map's whole set-up for a viewpoint at offsets x0, y0 and height
// h from a w x l rectangle.
RectangleSetup<double> double_setup(double x0, double y0, double h, double w, double l) {
  auto r = make_setup<double>(x0, y0, h, w, l);
  r.solid_angle = setup_solid_angle(r);
  add_sampling(r);
  return r;
}

}  // namespace

RectangleFrame::RectangleFrame(Vec3 c, Vec3 ex, Vec3 ey) {
  const Vec3d exd(ex), eyd(ey);
  const double wd = glm::length(exd), ld = glm::length(eyd);
  if (!(wd > 0.0) || !(ld > 0.0)) return;
  corner_d = Vec3d(c);
  x_d = exd / wd;
  y_d = eyd / ld;
  z_d = glm::cross(x_d, y_d);
  corner = c;
  x = Vec3(x_d);
  y = Vec3(y_d);
  width = float(wd);
  height = float(ld);
}

SphericalRectangleF::SphericalRectangleF(const RectangleFrame& frame, Vec3 origin) : m_frame(&frame) {
  if (!(frame.width > 0.0f)) return;
  // The viewpoint's offsets in double (nine products): x0, y0 and the height.
  const Vec3d d = frame.corner_d - Vec3d(origin);
  m_x0d = glm::dot(d, frame.x_d);
  m_y0d = glm::dot(d, frame.y_d);
  m_hd = std::abs(glm::dot(d, frame.z_d));
  if (!(m_hd > 0.0)) return;  // the viewpoint lies in the rectangle's plane
  // The float map works in units of the largest offset or extent, so that
  // r^3 neither overflows nor underflows whatever the scene's scale.
  const double unit = std::max({std::abs(m_x0d), std::abs(m_y0d), m_hd, double(frame.width), double(frame.height)});
  const double inv = 1.0 / unit;
  m_unit = float(unit);
  m_x0 = float(m_x0d * inv);
  m_y0 = float(m_y0d * inv);
  m_h = float(m_hd * inv);
  m_w = float(double(frame.width) * inv);
  m_l = float(double(frame.height) * inv);
  m_solid_angle = setup_solid_angle(make_setup<float>(m_x0, m_y0, m_h, m_w, m_l));
}

Vec3 SphericalRectangleF::sample(Vec2 u, bool* in_double) const {
  if (in_double) *in_double = true;
  if (samples_in_double()) return sample_double(u);
  auto r = make_setup<float>(m_x0, m_y0, m_h, m_w, m_l);
  r.solid_angle = m_solid_angle;
  add_sampling(r);
  float x, y;
  if (!sample_local<float>(r, u.x, u.y, &x, &y)) return sample_double(u);
  if (in_double) *in_double = false;
  return on_rectangle((x - m_x0) * m_unit, (y - m_y0) * m_unit);
}

Vec3 SphericalRectangleF::sample_double(Vec2 u) const {
  const RectangleSetup<double> r = double_setup(m_x0d, m_y0d, m_hd, double(m_frame->width), double(m_frame->height));
  double x, y;
  sample_local<double>(r, double(u.x), double(u.y), &x, &y);
  return on_rectangle(float(x - m_x0d), float(y - m_y0d));
}

void SphericalRectangleF::sample_n(std::span<const Vec2> u, std::span<Vec3> out) const {
  // The double map's set-up, made at the first sample that needs it.
  std::optional<RectangleSetup<double>> in_double;
  const auto sample_in_double = [&](Vec2 uj) {
    if (!in_double) in_double = double_setup(m_x0d, m_y0d, m_hd, double(m_frame->width), double(m_frame->height));
    double x, y;
    sample_local<double>(*in_double, double(uj.x), double(uj.y), &x, &y);
    return on_rectangle(float(x - m_x0d), float(y - m_y0d));
  };
  if (samples_in_double()) {
    for (size_t j = 0; j < u.size(); ++j) out[j] = sample_in_double(u[j]);
    return;
  }
  // The float map's set-up once; each sample as in sample().
  auto r = make_setup<float>(m_x0, m_y0, m_h, m_w, m_l);
  r.solid_angle = m_solid_angle;
  add_sampling(r);
  for (size_t j = 0; j < u.size(); ++j) {
    float x, y;
    const bool accurate = sample_local<float>(r, u[j].x, u[j].y, &x, &y);
    out[j] = accurate ? on_rectangle((x - m_x0) * m_unit, (y - m_y0) * m_unit) : sample_in_double(u[j]);
  }
}

Vec3 SphericalRectangleF::on_rectangle(float dx, float dy) const {
  // Rebuilt from the corner, so that the point lies in the plane.
  const RectangleFrame& f = *m_frame;
  return f.corner + std::clamp(dx, 0.0f, f.width) * f.x + std::clamp(dy, 0.0f, f.height) * f.y;
}

float rectangle_solid_angle(const RectangleFrame& frame, Vec3 origin) {
  return SphericalRectangleF(frame, origin).solid_angle();
}

}  // namespace radiant
