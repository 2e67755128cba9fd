// The closed forms behind the analytic estimator: Snyder's horizon-clipped
// sphere, polygon clipping, and Arvo's (1995) irradiance-tensor moments of
// polygons (axial and double-axis), plus the Phong lobe's lune moments for
// constant environments. See /work/shared/CLOSED_FORMS.md for the formulas
// and the values the tests check.
#include "integrators/analytic.h"

#include <radiant/trig.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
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
    arc.theta = portable_atan2(s, glm::dot(a, b));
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
    total += 2.0 * portable_atan2(num, den);
  }
  return std::abs(total);
}

// The boundary sums S_k = sum_i (v . gamma_i) T_i^k(w), k = 0, 1, 2, ...,
// one k per call of next(), with the edge integrals T^k = int_0^theta
// (a cos(phi) + b sin(phi))^k dphi by the recurrence in CLOSED_FORMS.md; each
// arc's recurrence state lives on the stack, so that a moment of any order
// allocates nothing. next() gives the sums for v and for v = w (the same edge
// integrals), each the arcs' terms added in arc order.
class BoundarySums {
 public:
  struct Sums {
    double v, w;
  };

  BoundarySums(const Arcs& arcs, Vec3d w, Vec3d v) : m_n(arcs.n) {
    for (size_t i = 0; i < m_n; ++i) {
      const Arc& arc = arcs.arc[i];
      State& s = m_state[i];
      s.c = glm::dot(v, arc.gamma);
      s.cw = glm::dot(w, arc.gamma);
      s.a = glm::dot(w, arc.u);
      s.b = glm::dot(w, arc.t);
      const double st = std::sin(arc.theta), ct = std::cos(arc.theta);
      s.f_end = s.a * ct + s.b * st;
      s.g_end = s.a * st - s.b * ct;
      s.ab2 = s.a * s.a + s.b * s.b;
      s.t_km2 = arc.theta;                 // T^0
      s.t_km1 = s.a * st + s.b * (1.0 - ct);  // T^1
      s.f_pow = s.f_end;                   // f_end^(k-1), a^(k-1) for k = 2
      s.a_pow = s.a;
      s.theta = arc.theta;
    }
  }

  // The size of the sums' terms (sum of theta_i (|v . gamma_i| + |w .
  // gamma_i|)), against which a tail counts as nothing.
  double scale() const {
    double scale = 0.0;
    for (size_t i = 0; i < m_n; ++i) scale += m_state[i].theta * (std::abs(m_state[i].c) + std::abs(m_state[i].cw));
    return scale;
  }

  // The largest |w . u| on the polygon's boundary, and whether w lies inside
  // (w . gamma_i > 0 on every arc: the polygon is convex). On each arc it is
  // the in-plane peak sqrt(a^2 + b^2) where the arc reaches its direction
  // (or the opposite one), else the larger end; a hair above, for rounding.
  double rho_max() const {
    double rho = 0.0;
    for (size_t i = 0; i < m_n; ++i) {
      const State& s = m_state[i];
      const bool peak_on_arc = (s.b >= 0.0 && s.g_end >= 0.0) || (s.b <= 0.0 && s.g_end <= 0.0);
      rho = std::max(rho, peak_on_arc ? std::sqrt(s.ab2) : std::max(std::abs(s.a), std::abs(s.f_end)));
    }
    return std::min(1.0, rho * (1.0 + 0x1p-40));
  }
  bool axis_inside() const {
    for (size_t i = 0; i < m_n; ++i)
      if (!(m_state[i].cw > 0.0)) return false;
    return true;
  }

  // The index k of the sums the next call returns.
  int k() const { return m_k; }

  Sums next() {
    Sums out{0.0, 0.0};
    for (size_t i = 0; i < m_n; ++i) {
      State& s = m_state[i];
      double t;
      if (m_k == 0) {
        t = s.t_km2;
      } else if (m_k == 1) {
        t = s.t_km1;
      } else {
        t = (s.g_end * s.f_pow + s.a_pow * s.b + double(m_k - 1) * s.ab2 * s.t_km2) / double(m_k);
        s.t_km2 = s.t_km1;
        s.t_km1 = t;
        s.f_pow *= s.f_end;
        s.a_pow *= s.a;
      }
      out.v += s.c * t;
      out.w += s.cw * t;
    }
    ++m_k;
    return out;
  }

 private:
  struct State {
    double c, cw, a, b, f_end, g_end, ab2, t_km2, t_km1, f_pow, a_pow, theta;
  };
  std::array<State, Polygon::kCapacity> m_state;
  size_t m_n;
  int m_k = 0;
};

// The moments' recurrences run in full up to this order (so moments of
// lower order are what they always were). Past it, a lobe that meets no
// edge is taken whole or not at all, leaving out at most kMomentTolerance
// times the size of the recurrence's terms.
constexpr int kMomentFullOrder = 128;
constexpr double kMomentTolerance = 0x1p-55;

struct AxialMoment {
  double tau;
  bool whole;  // the lobe was taken whole or not at all (with_v: S_(m+1) negligible)
};

// tau^m(w) from the boundary sums with v = w (the w sums of `sums`, which
// must stand at k = 0; k = 0..m-1 are consumed): the recurrence
// tau^j = ((j - 1) tau^(j-2) + S_(j-1)) / (j + 1) from tau^0 and tau^1.
// Past kMomentFullOrder, a lobe whose axis is far from every edge (|w . u|
// <= rho_max on the boundary, rho_max^m negligible) needs no recurrence: it
// is the whole lobe, 2 pi / (m + 1), when the axis is inside the polygon,
// else nothing, for the rest lies where (w . u)^m <= rho_max^m, on at most
// 2 pi sr. Then a sharp lobe costs m steps only where it straddles an edge.
// with_v: the v sum of index m + 1 (|S| <= scale rho_max^(m+1)) must be
// negligible too.
AxialMoment axial_moment_from_sums(std::span<const Vec3d> polygon, BoundarySums& sums, int m, bool with_v) {
  const double omega = solid_angle(polygon);
  if (m == 0) return {omega, false};
  if (m > kMomentFullOrder) {
    const double scale = sums.scale();
    const double rest = (2.0 * kPiD * double(m + 1) + (with_v ? scale : 0.0)) * std::pow(sums.rho_max(), m);
    if (rest <= kMomentTolerance * (omega + scale))
      return {sums.axis_inside() ? 2.0 * kPiD / double(m + 1) : 0.0, true};
  }
  double tau_m2 = omega, tau_m1 = 0.5 * sums.next().w;  // tau^(j-2), tau^(j-1)
  for (int j = 2; j <= m; ++j) {
    const double tau = (double(j - 1) * tau_m2 + sums.next().w) / double(j + 1);
    tau_m2 = tau_m1;
    tau_m1 = tau;
  }
  return {tau_m1, false};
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
    const Vec3d a = polygon[i], b = polygon[i + 1 == n ? 0 : i + 1];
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
  BoundarySums sums(arcs, w, w);
  return std::max(0.0, axial_moment_from_sums(polygon, sums, m, false).tau);
}

double double_axis_moment(std::span<const Vec3d> polygon, Vec3d w, Vec3d v, int m) {
  if (polygon.size() < 3 || m < 0) return 0.0;
  const Arcs arcs = polygon_arcs(polygon);
  if (arcs.n < 3) return 0.0;
  // tau^(m-1)(w) from the sums with v = w (k < m - 1), then S_m for v from
  // the same edge integrals.
  BoundarySums sums(arcs, w, v);
  if (m == 0) return std::max(0.0, 0.5 * sums.next().v);
  const AxialMoment tau = axial_moment_from_sums(polygon, sums, m - 1, true);
  if (tau.whole) return std::max(0.0, double(m) * glm::dot(w, v) * tau.tau / double(m + 2));
  while (sums.k() < m) sums.next();
  const double s_m = sums.next().v;
  return std::max(0.0, (double(m) * glm::dot(w, v) * tau.tau + s_m) / double(m + 2));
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
  // Per edge one square root (|a x b|): the degenerate-edge test compares
  // squares.
  double sum = 0.0;
  for (size_t i = 0; i < count; ++i) {
    const Vec3d a = polygon[i], b = polygon[i + 1 == count ? 0 : i + 1];
    const Vec3d c = glm::cross(a, b);
    const double s2 = glm::dot(c, c);
    if (!(s2 > 1e-30 * glm::dot(a, a) * glm::dot(b, b))) continue;
    const double s = std::sqrt(s2);
    sum += portable_atan2(s, glm::dot(a, b)) * glm::dot(n, c) / s;
  }
  return 0.5 * std::abs(sum);
}

double lune_moment(double cos_theta, int m) {
  cos_theta = std::clamp(cos_theta, -1.0, 1.0);
  const double theta = std::acos(cos_theta), sin_theta = std::sin(theta);
  // W_j = int_0^pi sin^j and M_j by their recurrences from j = 0, 1, two
  // terms of each kept (nothing allocated).
  double w_jm2 = kPiD, w_jm1 = 2.0;                                     // W_(j-2), W_(j-1)
  double m_jm2 = 2.0 * (kPiD - theta), m_jm1 = kPiD * (1.0 + cos_theta) / 2.0;  // M_(j-2), M_(j-1)
  if (m <= 0) return m_jm2;
  // As for the polygons' axial moments, past kMomentFullOrder a lobe above
  // the horizon and far from it (r . u <= sin(theta) beyond it) is whole.
  if (m > kMomentFullOrder && cos_theta > 0.0 &&
      2.0 * kPiD * double(m + 1) * std::pow(sin_theta, m) <= kMomentTolerance * 3.0 * kPiD)
    return 2.0 * kPiD / double(m + 1);
  double sin_pow = sin_theta;  // sin^(j-1) for j = 2
  for (int j = 2; j <= m; ++j) {
    const double m_j = (double(j - 1) * m_jm2 + cos_theta * sin_pow * w_jm1) / double(j + 1);
    const double w_j = double(j - 1) / double(j) * w_jm2;
    m_jm2 = m_jm1;
    m_jm1 = m_j;
    w_jm2 = w_jm1;
    w_jm1 = w_j;
    sin_pow *= sin_theta;
  }
  return m_jm1;
}

double normalized_phong_albedo(double cos_theta, int p) {
  if (p < 1) return 0.0;
  cos_theta = std::clamp(cos_theta, -1.0, 1.0);
  const double sin_theta = std::sqrt(std::max(0.0, 1.0 - cos_theta * cos_theta));
  const double sin_p = std::pow(sin_theta, p);
  // Wallis' integrals W_j = int_0^pi sin^j (W_p <= pi), by the recurrence,
  // nothing allocated; past kMomentFullOrder only where sin^p W_p counts.
  double w_jm2 = kPiD, w_jm1 = 2.0;  // W_(j-2), W_(j-1)
  if (p <= kMomentFullOrder || kPiD * sin_p > kMomentTolerance * 2.0 * kPiD) {
    for (int j = 2; j <= p; ++j) {
      const double w_j = double(j - 1) / double(j) * w_jm2;
      w_jm2 = w_jm1;
      w_jm1 = w_j;
    }
  } else {
    w_jm1 = 0.0;
  }
  return (double(p) * cos_theta * lune_moment(cos_theta, p - 1) + sin_p * w_jm1) / (2.0 * kPiD);
}

}  // namespace radiant::analytic
