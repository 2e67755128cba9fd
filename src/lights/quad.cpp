#include "lights/quad.h"

#include <radiant/params.h>

#include <radiant/scene_builder.h>
#include "lights/stand_in.h"

#include <array>

namespace radiant {

QuadLight::QuadLight(Vec3 corner, Vec3 edge_u, Vec3 edge_v, Rgb radiance)
    : m_corner(corner), m_edge_u(edge_u), m_edge_v(edge_v), m_radiance(radiance) {
  const Vec3 c = glm::cross(edge_u, edge_v);
  m_area = glm::length(c);
  m_normal = c / m_area;
  const float cos_edges = glm::dot(edge_u, edge_v) / (glm::length(edge_u) * glm::length(edge_v));
  m_rectangle = std::abs(cos_edges) < 1e-5f;
  if (m_rectangle) m_frame = RectangleFrame(corner, edge_u, edge_v);
}

std::unique_ptr<Light> QuadLight::create(const ParamSet& params, SceneBuilder& builder) {
  const Vec3 corner = params.get_vec3("corner");
  const Vec3 eu = params.get_vec3("edge_u"), ev = params.get_vec3("edge_v");
  SceneBuilder::check_quad_edges(params, eu, ev);
  const Rgb radiance = params.get_rgb("radiance", Rgb(1.0f));
  builder.add_mesh(SceneBuilder::quad_mesh(corner, eu, ev), {}, builder.next_light_index(), glm::normalize(eu));
  return std::make_unique<QuadLight>(corner, eu, ev, radiance);
}

bool QuadLight::faces(Vec3 p) const { return glm::dot(p - m_corner, m_normal) > 0.0f; }

double QuadLight::solid_angle(Vec3 p) const {
  if (!faces(p)) return 0.0;
  if (m_rectangle) return SphericalRectangle(p, m_corner, m_edge_u, m_edge_v).solid_angle();
  const Vec3 far = m_corner + m_edge_u + m_edge_v;
  return triangle_solid_angle(p, m_corner, m_corner + m_edge_u, far) +
         triangle_solid_angle(p, m_corner, far, m_corner + m_edge_v);
}

namespace {

bool in_triangle_warp_range(double omega) {
  return omega >= kMinSphericalSolidAngle && omega <= kMaxSphericalTriangleSolidAngle;
}

}  // namespace

double QuadLight::warp_solid_angle(Vec3 p) const {
  if (m_rectangle) {
    const double omega = rectangle_solid_angle(m_frame, p);
    return omega >= kMinSphericalSolidAngle ? omega : 0.0;
  }
  // Two triangles: each must be within the triangle warp's accurate range.
  const Vec3 far = m_corner + m_edge_u + m_edge_v;
  const double first = triangle_solid_angle(p, m_corner, m_corner + m_edge_u, far);
  const double second = triangle_solid_angle(p, m_corner, far, m_corner + m_edge_v);
  return in_triangle_warp_range(first) && in_triangle_warp_range(second) ? first + second : 0.0;
}

std::optional<LightSample> QuadLight::sample_li(const ShadingPoint& sp, Vec2 u, LightStrategy strategy) const {
  if (!faces(sp.p)) return std::nullopt;
  if (strategy == LightStrategy::Best) {
    bool fallback = false;
    auto s = m_rectangle ? sample_rectangle(sp, u, &fallback) : sample_triangles(sp, u, &fallback);
    if (!fallback) return s;
  }
  return sample_area(sp, u);
}

std::optional<LightSample> QuadLight::sample_rectangle(const ShadingPoint& sp, Vec2 u, bool* fallback) const {
  const SphericalRectangleF sr(m_frame, sp.p);
  if (!(sr.solid_angle() >= kMinSphericalSolidAngle)) {
    *fallback = true;
    return std::nullopt;
  }
  return to_sample(sp, sr.sample(u), sr.solid_angle());
}

std::optional<LightSample> QuadLight::sample_triangles(const ShadingPoint& sp, Vec2 u, bool* fallback) const {
  const Vec3 far = m_corner + m_edge_u + m_edge_v;
  const SphericalTriangle first = SphericalTriangle::from_points(sp.p, m_corner, m_corner + m_edge_u, far);
  const SphericalTriangle second = SphericalTriangle::from_points(sp.p, m_corner, far, m_corner + m_edge_v);
  if (!in_triangle_warp_range(first.solid_angle()) || !in_triangle_warp_range(second.solid_angle())) {
    *fallback = true;
    return std::nullopt;
  }
  return sample_in_triangles(sp, first, second, u);
}

std::optional<LightSample> QuadLight::sample_in_triangles(const ShadingPoint& sp, const SphericalTriangle& first,
                                                          const SphericalTriangle& second, Vec2 u) const {
  // Pick a triangle by its share of the solid angle, reuse u.x within it,
  // and intersect the sampled direction with the quad's plane.
  const double omega = first.solid_angle() + second.solid_angle();
  const double split = first.solid_angle() / omega;
  Vec3 w;
  if (u.x < split) {
    w = first.sample({std::min(float(u.x / split), kOneMinusEpsilon), u.y});
  } else {
    w = second.sample({std::min(float((u.x - split) / (1.0 - split)), kOneMinusEpsilon), u.y});
  }
  const float denom = glm::dot(w, m_normal);
  if (!(denom < 0.0f)) return std::nullopt;
  return to_sample(sp, sp.p + (glm::dot(m_corner - sp.p, m_normal) / denom) * w, omega);
}

void QuadLight::sample_li_n(const ShadingPoint& sp, std::span<const Vec2> u, LightStrategy strategy,
                            std::span<std::optional<LightSample>> out) const {
  const size_t n = u.size();
  if (!faces(sp.p)) {
    for (size_t j = 0; j < n; ++j) out[j] = std::nullopt;
    return;
  }
  // Best: the solid-angle warp set up once for the receiver, as sample_li
  // would for each sample (the same points, the same fallback to area).
  if (strategy == LightStrategy::Best && m_rectangle) {
    const SphericalRectangleF sr(m_frame, sp.p);
    if (sr.solid_angle() >= kMinSphericalSolidAngle) {
      constexpr size_t kChunk = 16;  // points on the stack, a chunk at a time
      std::array<Vec3, kChunk> points;
      for (size_t begin = 0; begin < n; begin += kChunk) {
        const size_t count = std::min(kChunk, n - begin);
        sr.sample_n(u.subspan(begin, count), std::span<Vec3>(points).first(count));
        for (size_t i = 0; i < count; ++i) out[begin + i] = to_sample(sp, points[i], sr.solid_angle());
      }
      return;
    }
  } else if (strategy == LightStrategy::Best) {
    const Vec3 far = m_corner + m_edge_u + m_edge_v;
    const SphericalTriangle first = SphericalTriangle::from_points(sp.p, m_corner, m_corner + m_edge_u, far);
    const SphericalTriangle second = SphericalTriangle::from_points(sp.p, m_corner, far, m_corner + m_edge_v);
    if (in_triangle_warp_range(first.solid_angle()) && in_triangle_warp_range(second.solid_angle())) {
      for (size_t j = 0; j < n; ++j) out[j] = sample_in_triangles(sp, first, second, u[j]);
      return;
    }
  }
  for (size_t j = 0; j < n; ++j) out[j] = sample_area(sp, u[j]);
}

std::optional<LightSample> QuadLight::to_sample(const ShadingPoint& sp, Vec3 point, double omega) const {
  const Vec3 d = point - sp.p;
  const float dist = glm::length(d);
  if (!(dist > 0.0f)) return std::nullopt;
  LightSample s;
  s.wi = d / dist;
  s.dist = dist;
  s.li = m_radiance;
  s.pdf = static_cast<float>(1.0 / omega);
  return s;
}

std::optional<LightSample> QuadLight::sample_area(const ShadingPoint& sp, Vec2 u) const {
  const Vec3 point = m_corner + u.x * m_edge_u + u.y * m_edge_v;
  return sample_from_area(sp, point, m_normal, m_radiance, 1.0f / m_area);
}

float QuadLight::area_pdf(Vec3 wi, const LightHit& hit) const {
  const float cos_light = -glm::dot(m_normal, wi);
  if (!(cos_light > 0.0f)) return 0.0f;
  return hit.dist * hit.dist / (m_area * cos_light);
}

float QuadLight::pdf_li(const ShadingPoint& sp, Vec3 wi, const LightHit& hit, LightStrategy strategy) const {
  if (!faces(sp.p)) return 0.0f;
  if (strategy == LightStrategy::Best) {
    const double omega = warp_solid_angle(sp.p);
    if (omega > 0.0) return static_cast<float>(1.0 / omega);
  }
  return area_pdf(wi, hit);
}

Rgb QuadLight::le(Vec3 wi, const LightHit& hit) const {
  return glm::dot(hit.n, wi) < 0.0f ? m_radiance : Rgb(0.0f);
}

StandIn QuadLight::stand_in() const {
  StandIn s;
  const Vec3 centre = m_corner + 0.5f * (m_edge_u + m_edge_v);
  s.lights.push_back(std::make_unique<StandInPointLight>(
      centre, Rgb(0.0f), std::vector<StandInPointLight::Face>{{m_normal, m_radiance * m_area}}, 0.0f));
  s.description = "quad -> point light at its centre, intensity L A cos(theta)";
  return s;
}

}  // namespace radiant
