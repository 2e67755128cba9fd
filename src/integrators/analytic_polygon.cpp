// The closed forms behind the analytic estimator: Snyder's horizon-clipped
// sphere, polygon clipping, and Arvo's (1995) irradiance-tensor moments of
// polygons (axial and double-axis), plus the Phong lobe's lune moments for
// constant environments. See /work/shared/CLOSED_FORMS.md for the formulas
// and the values the tests check.
#include "integrators/analytic.h"

#include <cmath>
#include <stdexcept>
#include <vector>
#include <numbers>

namespace radiant::analytic {

namespace {

constexpr double kPiD = std::numbers::pi;

// One edge of a polygon projected onto the unit sphere: its arc from u to the
// next vertex, of angle theta, with the unit tangent t at u and the unit
// normal gamma of the arc's plane (oriented so that boundary sums are
// positive for the polygon's interior).
struct Arc {
  Vec3d u, t, gamma;
  double theta;
};

// The arcs of a polygon, on the stack (at most one per vertex).
struct Arcs {
  std::array<Arc, Polygon::kCapacity> arc;
  size_t n = 0;
  const Arc* begin() const { return arc.data(); }
  const Arc* end() const { return arc.data() + n; }
};

// The arcs of a polygon as seen from the origin, oriented consistently.
// Degenerate edges (coincident directions) are dropped: they bound nothing.
Arcs polygon_arcs(std::span<const Vec3d> polygon) {
  Polygon dirs;
  for (const Vec3d& p : polygon) {
    const double len = glm::length(p);
    if (len > 0.0 && dirs.n < Polygon::kCapacity) dirs.push(p / len);
  }
  Arcs arcs;
  if (dirs.n < 3) return arcs;
  Vec3d centre(0.0);
  for (const Vec3d& d : dirs.vertices()) centre += d;
  double orientation = 0.0;
  for (size_t i = 0; i < dirs.n; ++i) {
    const Vec3d a = dirs.v[i], b = dirs.v[(i + 1) % dirs.n];
    const Vec3d c = glm::cross(a, b);
    const double s = glm::length(c);
    if (!(s > 1e-15)) continue;
    Arc& arc = arcs.arc[arcs.n++];
    arc.u = a;
    arc.theta = std::atan2(s, glm::dot(a, b));
    arc.gamma = c / s;
    const Vec3d tangent = b - glm::dot(a, b) * a;
    arc.t = tangent / glm::length(tangent);
    orientation += arc.theta * glm::dot(centre, arc.gamma);
  }
  // Lambert's formula for the direction of the polygon's centre must come out
  // positive; flip the arcs' planes otherwise.
  if (orientation < 0.0)
    for (size_t i = 0; i < arcs.n; ++i) arcs.arc[i].gamma = -arcs.arc[i].gamma;
  return arcs;
}

// Solid angle of a convex spherical polygon: a fan of triangles, each by
// Van Oosterom and Strackee's (1983) formula.
double solid_angle(std::span<const Vec3d> polygon) {
  Polygon d;
  for (const Vec3d& p : polygon) {
    const double len = glm::length(p);
    if (len > 0.0 && d.n < Polygon::kCapacity) d.push(p / len);
  }
  if (d.n < 3) return 0.0;
  double total = 0.0;
  for (size_t i = 1; i + 1 < d.n; ++i) {
    const double num = glm::dot(d.v[0], glm::cross(d.v[i], d.v[i + 1]));
    const double den = 1.0 + glm::dot(d.v[0], d.v[i]) + glm::dot(d.v[i], d.v[i + 1]) + glm::dot(d.v[i + 1], d.v[0]);
    total += 2.0 * std::atan2(num, den);
  }
  return std::abs(total);
}

// The boundary sums S_k = sum_i (v . gamma_i) T_i^k(w), k = 0..kmax, with
// the edge integrals T^k = int_0^theta (a cos(phi) + b sin(phi))^k dphi by
// the recurrence in CLOSED_FORMS.md, accumulated arc by arc. With `sw`, the
// sums for v = w as well, up to kmax - 1, from the same edge integrals.
std::vector<double> boundary_sums(const Arcs& arcs, Vec3d w, Vec3d v, int kmax, std::vector<double>* sw = nullptr) {
  std::vector<double> S(size_t(kmax) + 1, 0.0);
  if (sw) sw->assign(size_t(std::max(kmax, 1)), 0.0);
  for (const Arc& arc : arcs) {
    const double c = glm::dot(v, arc.gamma), cw = glm::dot(w, arc.gamma);
    const double a = glm::dot(w, arc.u), b = glm::dot(w, arc.t);
    const double st = std::sin(arc.theta), ct = std::cos(arc.theta);
    const double f_end = a * ct + b * st, g_end = a * st - b * ct, ab2 = a * a + b * b;
    double t_km2 = arc.theta, t_km1 = a * st + b * (1.0 - ct);  // T^0, T^1
    S[0] += c * t_km2;
    if (kmax >= 1) S[1] += c * t_km1;
    if (sw) {
      (*sw)[0] += cw * t_km2;
      if (kmax >= 2) (*sw)[1] += cw * t_km1;
    }
    double f_pow = f_end, a_pow = a;  // f_end^(k-1), a^(k-1) for k = 2
    for (int k = 2; k <= kmax; ++k) {
      const double t_k = (g_end * f_pow + a_pow * b + double(k - 1) * ab2 * t_km2) / double(k);
      S[size_t(k)] += c * t_k;
      if (sw && k < kmax) (*sw)[size_t(k)] += cw * t_k;
      t_km2 = t_km1;
      t_km1 = t_k;
      f_pow *= f_end;
      a_pow *= a;
    }
  }
  return S;
}

// tau^m(w), given the boundary sums with v = w.
double axial_moment_from_sums(std::span<const Vec3d> polygon, const std::vector<double>& S, int m) {
  if (m == 0) return solid_angle(polygon);
  if (m == 1) return 0.5 * S[0];
  double tau_m2 = solid_angle(polygon), tau_m1 = 0.5 * S[0];  // tau^(j-2), tau^(j-1)
  for (int j = 2; j <= m; ++j) {
    const double tau = (double(j - 1) * tau_m2 + S[size_t(j - 1)]) / double(j + 1);
    tau_m2 = tau_m1;
    tau_m1 = tau;
  }
  return tau_m1;
}

}  // namespace

double sphere_irradiance(double sin_s, double cos_theta) {
  sin_s = std::clamp(sin_s, 0.0, 1.0);
  cos_theta = std::clamp(cos_theta, -1.0, 1.0);
  const double s = std::asin(sin_s), theta = std::acos(cos_theta);
  if (theta <= kPiD / 2 - s) return kPiD * sin_s * sin_s * cos_theta;
  if (theta >= kPiD / 2 + s) return 0.0;
  // Straddling the horizon (Snyder 1996).
  const double sin_theta = std::sin(theta);
  const double x = std::sqrt(std::max(0.0, 1.0 - sin_s * sin_s)) / sin_s;  // cot(s)
  const double y = std::clamp(-x * cos_theta / sin_theta, -1.0, 1.0);
  const double t = sin_theta * std::sqrt(std::max(0.0, 1.0 - y * y));
  return (cos_theta * std::acos(y) - x * t) * sin_s * sin_s + std::atan(t / x);
}

Polygon::Polygon(std::initializer_list<Vec3d> vertices) {
  if (vertices.size() > kCapacity) throw std::length_error("analytic::Polygon: too many vertices");
  for (const Vec3d& p : vertices) push(p);
}

Polygon clip_polygon(std::span<const Vec3d> polygon, Vec3d plane_normal) {
  if (polygon.size() >= Polygon::kCapacity) throw std::length_error("analytic::clip_polygon: too many vertices");
  Polygon out;
  const size_t n = polygon.size();
  for (size_t i = 0; i < n; ++i) {
    const Vec3d a = polygon[i], b = polygon[(i + 1) % n];
    const double da = glm::dot(plane_normal, a), db = glm::dot(plane_normal, b);
    if (da >= 0.0) out.push(a);
    if ((da >= 0.0) != (db >= 0.0)) {
      const double t = da / (da - db);
      out.push(a + t * (b - a));
    }
  }
  return out;
}

double axial_moment(std::span<const Vec3d> polygon, Vec3d w, int m) {
  if (polygon.size() < 3 || m < 0) return 0.0;
  const Arcs arcs = polygon_arcs(polygon);
  if (arcs.n < 3) return 0.0;
  if (m == 0) return solid_angle(polygon);
  const std::vector<double> S = boundary_sums(arcs, w, w, m - 1);
  return std::max(0.0, axial_moment_from_sums(polygon, S, m));
}

double double_axis_moment(std::span<const Vec3d> polygon, Vec3d w, Vec3d v, int m) {
  if (polygon.size() < 3 || m < 0) return 0.0;
  const Arcs arcs = polygon_arcs(polygon);
  if (arcs.n < 3) return 0.0;
  std::vector<double> Sw;  // v = w, up to m - 1: the same edge integrals
  const std::vector<double> Sv = boundary_sums(arcs, w, v, m, &Sw);
  if (m == 0) return std::max(0.0, 0.5 * Sv[0]);
  const double tau = axial_moment_from_sums(polygon, Sw, m - 1);
  return std::max(0.0, (double(m) * glm::dot(w, v) * tau + Sv[size_t(m)]) / double(m + 2));
}

double polygon_irradiance(std::span<const Vec3d> polygon, Vec3d n) {
  return clipped_polygon_irradiance(clip_polygon(polygon, n), n);
}

double clipped_polygon_irradiance(std::span<const Vec3d> polygon, Vec3d n) {
  // Lambert's formula, sum over the edges of theta_i (n . gamma_i) / 2, with
  // the vertices as they are: the arc's angle and its plane's normal need no
  // unit vectors (atan2 of |a x b| and a . b). Above n's plane the sum is
  // positive in one orientation and negative in the other.
  const size_t count = polygon.size();
  if (count < 3) return 0.0;
  double sum = 0.0;
  for (size_t i = 0; i < count; ++i) {
    const Vec3d a = polygon[i], b = polygon[(i + 1) % count];
    const Vec3d c = glm::cross(a, b);
    const double s = glm::length(c);
    if (!(s > 1e-15 * glm::length(a) * glm::length(b))) continue;
    sum += std::atan2(s, glm::dot(a, b)) * glm::dot(n, c) / s;
  }
  return 0.5 * std::abs(sum);
}

double lune_moment(double cos_theta, int m) {
  cos_theta = std::clamp(cos_theta, -1.0, 1.0);
  const double theta = std::acos(cos_theta), sin_theta = std::sin(theta);
  // W_j = int_0^pi sin^j; M_j by the recurrence, from M_0 and M_1.
  std::vector<double> W(size_t(std::max(m, 1)) + 1), M(size_t(std::max(m, 1)) + 1);
  W[0] = kPiD;
  W[1] = 2.0;
  for (int j = 2; j <= m; ++j) W[j] = double(j - 1) / double(j) * W[j - 2];
  M[0] = 2.0 * (kPiD - theta);
  M[1] = kPiD * (1.0 + cos_theta) / 2.0;
  double sin_pow = sin_theta;  // sin^(j-1) for j = 2
  for (int j = 2; j <= m; ++j) {
    M[j] = (double(j - 1) * M[j - 2] + cos_theta * sin_pow * W[j - 1]) / double(j + 1);
    sin_pow *= sin_theta;
  }
  return M[m];
}

double normalized_phong_albedo(double cos_theta, int p) {
  if (p < 1) return 0.0;
  cos_theta = std::clamp(cos_theta, -1.0, 1.0);
  const double sin_theta = std::sqrt(std::max(0.0, 1.0 - cos_theta * cos_theta));
  // Wallis' integrals W_j = int_0^pi sin^j.
  std::vector<double> Ws(size_t(p) + 1);
  Ws[0] = kPiD;
  Ws[1] = 2.0;
  for (int j = 2; j <= p; ++j) Ws[j] = double(j - 1) / double(j) * Ws[j - 2];
  return (double(p) * cos_theta * lune_moment(cos_theta, p - 1) + std::pow(sin_theta, p) * Ws[p]) / (2.0 * kPiD);
}

}  // namespace radiant::analytic
