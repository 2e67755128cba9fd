#include <radiant/light.h>

namespace radiant {

StandIn Light::stand_in() const { return {}; }

void Light::sample_li_n(const ShadingPoint& sp, std::span<const Vec2> u, LightStrategy strategy,
                        std::span<std::optional<LightSample>> out) const {
  for (size_t j = 0; j < u.size(); ++j) out[j] = sample_li(sp, u[j], strategy);
}

void Light::sample_li_batch(const ReceiverPoints& points, Vec2 u, LightStrategy strategy,
                            std::span<LightSample> out) const {
  for (size_t i = 0; i < points.size(); ++i) {
    const auto s = sample_li(points.point(i), u, strategy);
    out[i] = s ? *s : LightSample{};
  }
}

std::optional<LightSample> sample_from_area(const ShadingPoint& sp, Vec3 point, Vec3 n, Rgb li, float pdf_area) {
  const Vec3 d = point - sp.p;
  const float dist = glm::length(d);
  if (!(dist > 0.0f)) return std::nullopt;
  LightSample s;
  s.wi = d / dist;
  const float cos_light = -glm::dot(n, s.wi);
  if (!(cos_light > 0.0f)) return std::nullopt;
  s.dist = dist;
  s.li = li;
  s.pdf = pdf_area * dist * dist / cos_light;
  if (!std::isfinite(s.pdf) || !(s.pdf > 0.0f)) return std::nullopt;
  return s;
}

}  // namespace radiant
