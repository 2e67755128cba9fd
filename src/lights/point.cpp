#include "lights/point.h"

#include <radiant/params.h>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace radiant {

bool read_inverse_square_falloff(const ParamSet& params) {
  const std::string falloff = params.get_string("falloff", "inverse_square");
  if (falloff == "inverse_square") return true;
  if (falloff == "none") return false;
  params.fail("falloff", "expected \"inverse_square\" or \"none\", got \"" + falloff + "\"");
}

std::unique_ptr<Light> PointLight::create(const ParamSet& params) {
  const Vec3 position = params.get_vec3("position");
  const Rgb intensity = params.get_rgb("intensity", Rgb(1.0f));
  const bool inverse_square = read_inverse_square_falloff(params);
  return std::make_unique<PointLight>(position, intensity, inverse_square);
}

// A point at the light itself receives nothing (li = 0).
inline LightSample PointLight::sample_at(Vec3 p) const {
  LightSample s;
  const Vec3 d = m_position - p;
  const float r2 = glm::dot(d, d);
  if (!(r2 > 0.0f)) return s;
  const float r = std::sqrt(r2);
  s.wi = d / r;
  s.li = m_inverse_square ? m_intensity / r2 : m_intensity;
  s.pdf = 1.0f;
  s.dist = r;
  s.delta = true;
  return s;
}

std::optional<LightSample> PointLight::sample_li(const ShadingPoint& sp, Vec2, LightStrategy) const {
  const LightSample s = sample_at(sp.p);
  if (!(s.pdf > 0.0f)) return std::nullopt;
  return s;
}

void PointLight::sample_li_batch(const ReceiverPoints& points, Vec2, LightStrategy,
                                 std::span<LightSample> out) const {
  size_t i = 0;
#if defined(__SSE2__)
  // Four points at a time, sample_at's operations in its order (d.d =
  // (x x + y y) + z z, wi = d / r, li = I / r2): the square root and the
  // divisions are IEEE operations in any width, so the samples are the same
  // to the bit. A group with a point at the light goes one at a time.
  const __m128 zero = _mm_setzero_ps();
  for (; i + 4 <= points.size(); i += 4) {
    const Vec3 q[4] = {points.p(i), points.p(i + 1), points.p(i + 2), points.p(i + 3)};
    __m128 d[3];
    for (int c = 0; c < 3; ++c)
      d[c] = _mm_sub_ps(_mm_set1_ps(m_position[c]), _mm_setr_ps(q[0][c], q[1][c], q[2][c], q[3][c]));
    const __m128 r2 = _mm_add_ps(_mm_add_ps(_mm_mul_ps(d[0], d[0]), _mm_mul_ps(d[1], d[1])), _mm_mul_ps(d[2], d[2]));
    if (_mm_movemask_ps(_mm_cmpgt_ps(r2, zero)) != 0xf) {
      for (int k = 0; k < 4; ++k) out[i + k] = sample_at(q[k]);
      continue;
    }
    const __m128 r = _mm_sqrt_ps(r2);
    alignas(16) float wi[3][4], li[3][4], dist[4];
    for (int c = 0; c < 3; ++c) {
      _mm_store_ps(wi[c], _mm_div_ps(d[c], r));
      const __m128 intensity = _mm_set1_ps(m_intensity[c]);
      _mm_store_ps(li[c], m_inverse_square ? _mm_div_ps(intensity, r2) : intensity);
    }
    _mm_store_ps(dist, r);
    for (int k = 0; k < 4; ++k) {
      LightSample& s = out[i + k];
      s.li = Rgb(li[0][k], li[1][k], li[2][k]);
      s.wi = Vec3(wi[0][k], wi[1][k], wi[2][k]);
      s.pdf = 1.0f;
      s.dist = dist[k];
      s.delta = true;
    }
  }
#endif
  for (; i < points.size(); ++i) out[i] = sample_at(points.p(i));
}

}  // namespace radiant
