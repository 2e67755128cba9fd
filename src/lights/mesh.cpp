#include "lights/mesh.h"

#include <radiant/scene.h>
#include <radiant/params.h>
#include <radiant/spherical.h>

#include <radiant/scene_builder.h>
#include "io/obj_mesh.h"
#include "lights/stand_in.h"

namespace radiant {

MeshLight::MeshLight(const TriangleMesh* mesh, std::vector<Rgb> face_radiance)
    : m_mesh(mesh), m_radiance(std::move(face_radiance)) {
  const size_t n = m_mesh->triangle_count();
  m_area.resize(n);
  m_normal.resize(n);
  std::vector<float> weights(n);
  double power = 0.0;
  for (size_t i = 0; i < n; ++i) {
    m_area[i] = m_mesh->area(i);
    m_normal[i] = m_mesh->face_normal(i);
    weights[i] = m_area[i] * luminance(triangle_radiance(i));
    power += double(weights[i]);
  }
  // A mesh that emits nothing visible still gets a valid (area) distribution.
  if (!(power > 0.0)) {
    for (size_t i = 0; i < n; ++i) weights[i] = m_area[i];
  }
  m_select = Distribution1D(weights);
  m_power = static_cast<float>(kPi * power);
}

std::unique_ptr<Light> MeshLight::create(const ParamSet& params, SceneBuilder& builder) {
  const auto path = params.get_file("file");
  const Rgb radiance = params.get_rgb("radiance", Rgb(1.0f));
  ObjData obj = load_obj(path, params.where("file"));
  builder.record_input(path, std::move(obj.digest), obj.mtl_files);
  double area = 0.0;
  for (size_t i = 0; i < obj.mesh.triangle_count(); ++i) area += obj.mesh.area(i);
  if (!(area > 0.0)) params.fail("file", "the mesh light has no area");
  const TriangleMesh* mesh =
      builder.add_mesh(std::make_unique<TriangleMesh>(std::move(obj.mesh)), {}, builder.next_light_index());
  return std::make_unique<MeshLight>(mesh, std::vector<Rgb>{radiance});
}

bool MeshLight::faces(size_t tri, Vec3 p) const {
  return glm::dot(p - m_mesh->vertex(tri, 0), m_normal[tri]) > 0.0f;
}

double MeshLight::warp_solid_angle(size_t tri, Vec3 p) const {
  const double omega = triangle_solid_angle(p, m_mesh->vertex(tri, 0), m_mesh->vertex(tri, 1), m_mesh->vertex(tri, 2));
  return omega >= kMinSphericalSolidAngle && omega <= kMaxSphericalTriangleSolidAngle ? omega : 0.0;
}

std::optional<LightSample> MeshLight::sample_li(const ShadingPoint& sp, Vec2 u, LightStrategy strategy) const {
  // Choose a triangle; u.x is reused within it.
  float p_tri, ux;
  const size_t tri = static_cast<size_t>(m_select.sample_discrete(u.x, &p_tri, &ux));
  if (!(p_tri > 0.0f) || !faces(tri, sp.p)) return std::nullopt;
  const Vec3 v0 = m_mesh->vertex(tri, 0), v1 = m_mesh->vertex(tri, 1), v2 = m_mesh->vertex(tri, 2);
  const Vec3 n = m_normal[tri];

  // A point on the triangle: by solid angle where the warp is accurate,
  // otherwise by area.
  double omega = 0.0;
  Vec3 point;
  if (strategy == LightStrategy::Best) {
    const SphericalTriangle st = SphericalTriangle::from_points(sp.p, v0, v1, v2);
    if (st.solid_angle() >= kMinSphericalSolidAngle && st.solid_angle() <= kMaxSphericalTriangleSolidAngle) {
      omega = st.solid_angle();
      const Vec3 w = st.sample({ux, u.y});
      const float denom = glm::dot(w, n);
      if (!(denom < 0.0f)) return std::nullopt;
      point = sp.p + (glm::dot(v0 - sp.p, n) / denom) * w;
    }
  }
  if (omega == 0.0) {
    const Vec2 b = square_to_uniform_triangle({ux, u.y});
    point = (1.0f - b.x - b.y) * v0 + b.x * v1 + b.y * v2;
    return sample_from_area(sp, point, n, triangle_radiance(tri), p_tri / m_area[tri]);
  }
  const Vec3 d = point - sp.p;
  const float dist = glm::length(d);
  if (!(dist > 0.0f)) return std::nullopt;
  LightSample s;
  s.wi = d / dist;
  s.dist = dist;
  s.li = triangle_radiance(tri);
  s.pdf = static_cast<float>(double(p_tri) / omega);
  if (!std::isfinite(s.pdf) || !(s.pdf > 0.0f)) return std::nullopt;
  return s;
}

float MeshLight::pdf_li(const ShadingPoint& sp, Vec3 wi, const LightHit& hit, LightStrategy strategy) const {
  if (hit.prim < 0 || size_t(hit.prim) >= m_area.size()) return 0.0f;
  const size_t tri = static_cast<size_t>(hit.prim);
  if (!faces(tri, sp.p)) return 0.0f;
  const float p_tri = m_select.probability(hit.prim);
  const double omega = strategy == LightStrategy::Best ? warp_solid_angle(tri, sp.p) : 0.0;
  if (omega > 0.0) return static_cast<float>(double(p_tri) / omega);
  const float cos_light = -glm::dot(m_normal[tri], wi);
  if (!(cos_light > 0.0f)) return 0.0f;
  return p_tri * hit.dist * hit.dist / (m_area[tri] * cos_light);
}

Rgb MeshLight::le(Vec3 wi, const LightHit& hit) const {
  if (hit.prim < 0 || size_t(hit.prim) >= m_area.size()) return Rgb(0.0f);
  return glm::dot(m_normal[hit.prim], wi) < 0.0f ? triangle_radiance(hit.prim) : Rgb(0.0f);
}

namespace {

// The cosine terms L A max(0, n.w) of a run's triangles, summed per bin of
// normals so that a curved run costs at most kBins terms: the cells of a
// cube map of 4 x 4 cells per face. A bin's term has the sum of its L A and
// its triangles' area-weighted mean normal (exact for equal normals, so for
// a planar run).
class NormalBins {
 public:
  void add(Vec3 n, float area, Rgb radiance_area) {
    const Vec3 m = glm::abs(n);
    const int a = m.x >= m.y && m.x >= m.z ? 0 : m.y >= m.z ? 1 : 2;  // the major axis
    const float major = std::abs(n[a]);
    const auto cell = [&](float c) { return std::clamp(static_cast<int>((c / major + 1.0f) * 2.0f), 0, 3); };
    const int key = (2 * a + (n[a] > 0.0f)) * 16 + 4 * cell(n[(a + 1) % 3]) + cell(n[(a + 2) % 3]);
    m_normal_sum[key] += Vec3d(n) * double(area);
    m_radiance_area[key] += radiance_area;
    m_used[key] = true;
  }
  std::vector<StandInPointLight::Face> faces() const {
    std::vector<StandInPointLight::Face> out;
    for (int k = 0; k < kBins; ++k)
      if (m_used[k]) out.push_back({Vec3(glm::normalize(m_normal_sum[k])), m_radiance_area[k]});
    return out;
  }

 private:
  static constexpr int kBins = 6 * 16;
  Vec3d m_normal_sum[kBins] = {};
  Rgb m_radiance_area[kBins] = {};
  bool m_used[kBins] = {};
};

}  // namespace

StandIn MeshLight::stand_in() const {
  // Runs of consecutive emitting triangles of about equal area.
  std::vector<size_t> emitting;
  double total = 0.0;
  for (size_t t = 0; t < m_area.size(); ++t) {
    if (!(m_area[t] > 0.0f) || is_black(triangle_radiance(t))) continue;
    emitting.push_back(t);
    total += m_area[t];
  }
  const int groups = static_cast<int>(std::min<size_t>(emitting.size(), kMaxStandIns));
  std::vector<std::vector<size_t>> runs(groups);
  double before = 0.0;
  for (size_t t : emitting) {
    runs[std::min(groups - 1, static_cast<int>(before / total * groups))].push_back(t);
    before += m_area[t];
  }

  StandIn s;
  const auto centroid = [&](size_t t) {
    return (m_mesh->vertex(t, 0) + m_mesh->vertex(t, 1) + m_mesh->vertex(t, 2)) / 3.0f;
  };
  for (const auto& run : runs) {
    if (run.empty()) continue;
    // The run's area-weighted centroid, moved onto its nearest triangle
    // centroid so that the point lies on the emitter.
    Vec3d c(0.0);
    double area = 0.0;
    NormalBins bins;
    for (size_t t : run) {
      c += double(m_area[t]) * Vec3d(centroid(t));
      area += m_area[t];
      bins.add(m_normal[t], m_area[t], triangle_radiance(t) * m_area[t]);
    }
    const Vec3 target(c / area);
    size_t nearest = run[0];
    for (size_t t : run)
      if (glm::length(centroid(t) - target) < glm::length(centroid(nearest) - target)) nearest = t;
    s.lights.push_back(std::make_unique<StandInPointLight>(centroid(nearest), Rgb(0.0f), bins.faces(), 0.0f));
  }
  s.description = "mesh -> " + std::to_string(s.lights.size()) +
                  " point light(s) on its triangles, intensity sum L A max(0, cos(theta))";
  return s;
}

}  // namespace radiant
