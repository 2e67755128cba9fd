#include "lights/light_test_support.h"

#include <radiant/hash.h>
#include <radiant/sampling.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace radiant::test {

std::optional<LightHit> hit_sphere(Vec3 center, float radius, Vec3 o, Vec3 d) {
  // Double precision and the perpendicular-distance form of the
  // discriminant, so that spheres far smaller than their distance work.
  const Vec3d oc = Vec3d(center) - Vec3d(o), dd = glm::normalize(Vec3d(d));
  const double b = glm::dot(oc, dd);
  const Vec3d perp = oc - b * dd;
  double disc = double(radius) * radius - glm::dot(perp, perp);
  // A float direction towards the silhouette may pass just outside it.
  if (disc < 0.0 && disc > -1e-2 * double(radius) * radius) disc = 0.0;
  if (disc < 0.0) return std::nullopt;
  const double h = std::sqrt(disc);
  double t = b - h;
  if (t <= 0.0) t = b + h;
  if (t <= 0.0) return std::nullopt;
  LightHit hit;
  const Vec3d p = Vec3d(o) + t * dd;
  hit.p = Vec3(p);
  hit.n = Vec3(glm::normalize(p - Vec3d(center)));
  hit.dist = float(t);
  hit.prim = 0;
  return hit;
}

std::optional<LightHit> hit_triangle(Vec3 p0, Vec3 p1, Vec3 p2, Vec3 o, Vec3 d, int prim) {
  // Moeller-Trumbore in double.
  const Vec3d a(p0), e1 = Vec3d(p1) - a, e2 = Vec3d(p2) - a, dd(d), od(o);
  const Vec3d pv = glm::cross(dd, e2);
  const double det = glm::dot(e1, pv);
  if (det == 0.0) return std::nullopt;
  const Vec3d tv = od - a;
  const double b1 = glm::dot(tv, pv) / det;
  if (b1 < 0.0 || b1 > 1.0) return std::nullopt;
  const Vec3d qv = glm::cross(tv, e1);
  const double b2 = glm::dot(dd, qv) / det;
  if (b2 < 0.0 || b1 + b2 > 1.0) return std::nullopt;
  const double t = glm::dot(e2, qv) / det;
  if (t <= 0.0) return std::nullopt;
  LightHit hit;
  hit.p = Vec3(od + t * dd);
  hit.n = Vec3(glm::normalize(glm::cross(e1, e2)));
  hit.dist = float(t * glm::length(dd));
  hit.prim = prim;
  return hit;
}

std::optional<LightHit> hit_triangles(const std::vector<Vec3>& tris, Vec3 o, Vec3 d) {
  std::optional<LightHit> best;
  for (size_t i = 0; i + 2 < tris.size(); i += 3) {
    const auto h = hit_triangle(tris[i], tris[i + 1], tris[i + 2], o, d, static_cast<int>(i / 3));
    if (h && (!best || h->dist < best->dist)) best = h;
  }
  return best;
}

std::vector<Vec3> quad_triangles(Vec3 c, Vec3 eu, Vec3 ev) {
  return {c, c + eu, c + eu + ev, c, c + eu + ev, c + ev};
}

DirectionMap identity_map() {
  return {[](Vec3 wi) -> std::optional<Vec3> { return wi; },
          [](Vec3 w2) -> std::optional<MappedDirection> { return MappedDirection{w2, 1.0, std::nullopt}; }};
}

namespace {

// A direction of the chi-square sphere from (z', phi').
Vec3 sphere_direction(double z, double phi) {
  const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
  return Vec3(Vec3d(r * std::cos(phi), r * std::sin(phi), z));
}

void to_z_phi(Vec3 w, double* z, double* phi) {
  *z = std::clamp(double(w.z), -1.0, 1.0);
  *phi = std::atan2(double(w.y), double(w.x));
  if (*phi < 0.0) *phi += 2.0 * M_PI;
}

// The eased coordinate of the surface maps: xi in [0, 1] (linear in z')
// becomes s = (1 - cos(pi xi)) / 2, whose derivative vanishes at both ends.
// The mapped density then falls to zero at the poles (where the chi-square
// test's integration cannot tell azimuths apart) and at the seams between
// triangles, so it is continuous everywhere.
double eased(double xi) { return 0.5 * (1.0 - std::cos(M_PI * xi)); }
double uneased(double s) { return std::acos(std::clamp(1.0 - 2.0 * s, -1.0, 1.0)) / M_PI; }
double eased_slope(double xi) { return 0.5 * M_PI * std::sin(M_PI * xi); }  // ds / dxi

}  // namespace

DirectionMap sphere_cap_map(Vec3 center, float radius, Vec3 p) {
  const Vec3d c(center);
  const double d = glm::length(Vec3d(p) - c), r = radius;
  const double cap = 1.0 - r / d;  // 1 - cos(gamma) at the rim
  const Frame frame = Frame::from_normal(Vec3(glm::normalize(Vec3d(p) - c)));
  const auto forward = [=](Vec3 wi) -> std::optional<Vec3> {
    const auto h = hit_sphere(center, radius, p, wi);
    if (!h) return std::nullopt;
    const Vec3d l(frame.to_local(h->n));
    const double omc = (l.x * l.x + l.y * l.y) / (1.0 + l.z);  // 1 - cos(gamma)
    return sphere_direction(1.0 - 2.0 * omc / cap, std::atan2(l.y, l.x));
  };
  const auto inverse = [=](Vec3 w2) -> std::optional<MappedDirection> {
    double z, phi;
    to_z_phi(w2, &z, &phi);
    z = std::max(z, -1.0 + 1e-4);  // the rim itself is tangent (cos_light = 0)
    const double omc = 0.5 * (1.0 - z) * cap;
    const double cos_g = 1.0 - omc, sin_g = std::sqrt(std::max(0.0, omc * (2.0 - omc)));
    const Vec3d local(sin_g * std::cos(phi), sin_g * std::sin(phi), cos_g);
    const Vec3d n = glm::normalize(local.x * Vec3d(frame.s) + local.y * Vec3d(frame.t) + local.z * Vec3d(frame.n));
    const Vec3d dir = c + r * n - Vec3d(p);
    const double t = glm::length(dir);
    const double cos_light = -glm::dot(n, dir) / t;
    if (!(cos_light > 0.0)) return std::nullopt;
    // d(omega_wi) = cos_light r^2 d(omega_n) / t^2, d(omega_n) = cap/2 d(omega').
    const double jacobian = r * r * cos_light / (t * t) * 0.5 * cap;
    return MappedDirection{Vec3(dir / t), jacobian, LightHit{Vec3(c + r * n), Vec3(n), float(t), 0}};
  };
  return {forward, inverse};
}

DirectionMap triangles_map(const std::vector<Vec3>& tris, Vec3 p) {
  // Triangle i is parameterised by (s, t) -> b1 = s (1 - t), b2 = s t
  // (Jacobian 2 A s: smooth, unlike the square-root warp, so that Simpson's
  // rule integrates the mapped density accurately).
  const int n = static_cast<int>(tris.size() / 3);
  const auto forward = [=](Vec3 wi) -> std::optional<Vec3> {
    const auto h = hit_triangles(tris, p, wi);
    if (!h) return std::nullopt;
    const Vec3d a(tris[3 * h->prim]), e1 = Vec3d(tris[3 * h->prim + 1]) - a, e2 = Vec3d(tris[3 * h->prim + 2]) - a;
    const Vec3d q = Vec3d(h->p) - a;
    const double d11 = glm::dot(e1, e1), d12 = glm::dot(e1, e2), d22 = glm::dot(e2, e2);
    const double q1 = glm::dot(q, e1), q2 = glm::dot(q, e2), det = d11 * d22 - d12 * d12;
    const double b1 = (d22 * q1 - d12 * q2) / det, b2 = (d11 * q2 - d12 * q1) / det;
    const double s = std::clamp(b1 + b2, 0.0, 1.0), t = s > 0.0 ? std::clamp(b2 / s, 0.0, 1.0) : 0.0;
    return sphere_direction(1.0 - 2.0 * (h->prim + uneased(s)) / n, 2.0 * M_PI * std::min(t, 1.0 - 1e-12));
  };
  const auto inverse = [=](Vec3 w2) -> std::optional<MappedDirection> {
    double z, phi;
    to_z_phi(w2, &z, &phi);
    const double ut = 0.5 * (1.0 - z) * n;
    const int i = std::clamp(static_cast<int>(ut), 0, n - 1);
    const double xi = std::clamp(ut - i, 0.0, 1.0);
    const double s = eased(xi), t = phi / (2.0 * M_PI);
    const Vec3d a(tris[3 * i]), v1(tris[3 * i + 1]), v2(tris[3 * i + 2]);
    const Vec3d point = a + s * (1.0 - t) * (v1 - a) + s * t * (v2 - a);
    const Vec3d ng = glm::cross(v1 - a, v2 - a);
    const double area = 0.5 * glm::length(ng);
    const Vec3d dir = point - Vec3d(p);
    const double dist = glm::length(dir);
    const double cos_light = -glm::dot(glm::normalize(ng), dir) / dist;
    if (!(cos_light > 0.0)) return std::nullopt;  // seen from behind
    // d(omega_wi) = cos_light dA / dist^2, dA = 2 A s ds dt, ds = slope dxi,
    // d(omega') = (4 pi / n) dxi dt.
    const double jacobian = cos_light * 2.0 * area * s * eased_slope(xi) * n / (4.0 * M_PI * dist * dist);
    return MappedDirection{Vec3(dir / dist), jacobian, LightHit{Vec3(point), Vec3(glm::normalize(ng)), float(dist), i}};
  };
  return {forward, inverse};
}

DirectionMap parallelogram_map(Vec3 corner, Vec3 eu, Vec3 ev, Vec3 p) {
  const std::vector<Vec3> tris = quad_triangles(corner, eu, ev);
  const Vec3d c(corner), u(eu), v(ev);
  const Vec3d ng = glm::cross(u, v);
  const double area = glm::length(ng);
  const Vec3d n = ng / area;
  const auto forward = [=](Vec3 wi) -> std::optional<Vec3> {
    const auto h = hit_triangles(tris, p, wi);
    if (!h) return std::nullopt;
    // (s, t) of the hit from the dual basis.
    const Vec3d q = Vec3d(h->p) - c;
    const double s = glm::dot(glm::cross(q, v), n) / area, t = glm::dot(glm::cross(u, q), n) / area;
    return sphere_direction(1.0 - 2.0 * uneased(std::clamp(s, 0.0, 1.0)), 2.0 * M_PI * std::clamp(t, 0.0, 1.0 - 1e-12));
  };
  const auto inverse = [=](Vec3 w2) -> std::optional<MappedDirection> {
    double z, phi;
    to_z_phi(w2, &z, &phi);
    const double xi = 0.5 * (1.0 - z), s = eased(xi), t = phi / (2.0 * M_PI);
    const Vec3d point = c + s * u + t * v;
    const Vec3d dir = point - Vec3d(p);
    const double dist = glm::length(dir);
    const double cos_light = -glm::dot(n, dir) / dist;
    if (!(cos_light > 0.0)) return std::nullopt;
    // d(omega_wi) = cos_light A ds dt / dist^2, ds = slope dxi, d(omega') = 4 pi dxi dt.
    const double jacobian = cos_light * area * eased_slope(xi) / (4.0 * M_PI * dist * dist);
    const int prim = s <= t ? 1 : 0;  // quad_mesh: triangle 0 below the diagonal s = t
    return MappedDirection{Vec3(dir / dist), jacobian, LightHit{Vec3(point), Vec3(n), float(dist), prim}};
  };
  return {forward, inverse};
}

DirectionMap latlong_map() {
  const auto forward = [=](Vec3 wi) -> std::optional<Vec3> {
    double u = std::atan2(double(wi.x), -double(wi.z)) / (2.0 * M_PI);
    if (u < 0.0) u += 1.0;
    const double v = std::acos(std::clamp(double(wi.y), -1.0, 1.0)) / M_PI;
    return sphere_direction(1.0 - 2.0 * v, 2.0 * M_PI * u);
  };
  const auto inverse = [=](Vec3 w2) -> std::optional<MappedDirection> {
    double z, phi;
    to_z_phi(w2, &z, &phi);
    const double theta = M_PI * 0.5 * (1.0 - z);
    // d(omega_wi) = 2 pi^2 sin(theta) du dv and d(omega') = 4 pi du dv.
    const Vec3 wi(Vec3d(std::sin(theta) * std::sin(phi), std::cos(theta), -std::sin(theta) * std::cos(phi)));
    return MappedDirection{wi, 0.5 * M_PI * std::sin(theta), LightHit{}};
  };
  return {forward, inverse};
}

Chi2Result light_chi2(const Light& light, const ShadingPoint& sp, LightStrategy strategy, const HitFunction& hit,
                      const DirectionMap& map, Chi2Options options) {
  const auto sample = [&](Vec2 u, float) -> std::optional<Vec3> {
    const auto s = light.sample_li(sp, u, strategy);
    if (!s || !(s->pdf > 0.0f)) return std::nullopt;
    return map.forward(s->wi);
  };
  const auto pdf = [&](Vec3 w2) -> double {
    const auto mapped = map.inverse(w2);
    if (!mapped) return 0.0;
    const Vec3 wi = mapped->wi;
    const double jacobian = mapped->jacobian;
    LightHit h;
    if (mapped->hit) {
      h = *mapped->hit;
    } else if (!light.is_environment()) {
      const auto found = hit(sp.p, wi);
      if (!found) return 0.0;
      h = *found;
    }
    return double(light.pdf_li(sp, wi, h, strategy)) * jacobian;
  };
  return chi2_test(sample, pdf, options);
}

int check_sample_pdf_consistency(const Light& light, const ShadingPoint& sp, LightStrategy strategy,
                                 const HitFunction& hit, int n, float tol, float inv_pdf_floor) {
  int ok = 0;
  for (int i = 0; i < n; ++i) {
    const uint64_t h = hash_values(uint64_t(i), 12345u);
    const Vec2 u(bits_to_unit_float(uint32_t(h)), bits_to_unit_float(uint32_t(h >> 32)));
    const auto s = light.sample_li(sp, u, strategy);
    if (!s) continue;
    ++ok;
    EXPECT_GT(s->pdf, 0.0f);
    EXPECT_TRUE(is_finite(s->li));
    EXPECT_NEAR(glm::length(s->wi), 1.0f, 1e-4f);
    LightHit lh;
    if (!light.is_environment()) {
      const auto found = hit(sp.p, s->wi);
      if (!found) {
        ADD_FAILURE() << "sample " << i << " misses the light";
        continue;
      }
      lh = *found;
      EXPECT_NEAR(lh.dist, s->dist, tol * s->dist) << "sample " << i;
    }
    const float pdf = light.pdf_li(sp, s->wi, lh, strategy);
    EXPECT_NEAR(1.0f / pdf, 1.0f / s->pdf, tol / s->pdf + inv_pdf_floor) << "sample " << i << " pdf " << s->pdf;
  }
  return ok;
}

Estimate inverse_pdf_estimate(const Light& light, const ShadingPoint& sp, LightStrategy strategy, int n,
                              uint64_t seed) {
  return estimate_of(
      [&](size_t i) {
        const uint64_t h = hash_values(uint64_t(i), seed);
        const Vec2 u(bits_to_unit_float(uint32_t(h)), bits_to_unit_float(uint32_t(h >> 32)));
        const auto s = light.sample_li(sp, u, strategy);
        return s && s->pdf > 0.0f ? 1.0 / double(s->pdf) : 0.0;
      },
      size_t(n));
}

}  // namespace radiant::test
