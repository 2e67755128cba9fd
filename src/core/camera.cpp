#include <radiant/camera.h>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace radiant {

Camera::Camera(const CameraDesc& desc) : m_desc(desc) {
  m_forward = glm::normalize(desc.look_at - desc.position);
  m_right = glm::normalize(glm::cross(m_forward, desc.up));
  m_up = glm::cross(m_right, m_forward);
  m_half_height = desc.projection == Projection::Perspective ? std::tan(0.5f * radians(desc.fov_y_degrees))
                                                             : 0.5f * desc.height;
}

Ray Camera::generate_ray(Vec2 film) const {
  // Map pixels to [-aspect, aspect] x [-1, 1] with +y up on the image plane.
  const float aspect = float(m_desc.width_px) / float(m_desc.height_px);
  const float sx = (2.0f * film.x / float(m_desc.width_px) - 1.0f) * aspect * m_half_height;
  const float sy = (1.0f - 2.0f * film.y / float(m_desc.height_px)) * m_half_height;
  Ray ray;
  if (m_desc.projection == Projection::Perspective) {
    ray.o = m_desc.position;
    ray.d = glm::normalize(m_forward + sx * m_right + sy * m_up);
  } else {
    ray.o = m_desc.position + sx * m_right + sy * m_up;
    ray.d = m_forward;
  }
  return ray;
}

void Camera::generate_rays(std::span<const Vec2> film, std::span<Ray> rays) const {
  size_t i = 0;
#if defined(__SSE2__)
  // Perspective rays four at a time, every operation of generate_ray in the
  // same order: (2x / w - 1) aspect h, (1 - 2y / h) h, forward + sx right +
  // sy up, then v / |v| as glm::normalize forms it, v (1 / sqrt(v.v)) with
  // v.v = (x x + y y) + z z.
  if (m_desc.projection == Projection::Perspective) {
    const __m128 one = _mm_set1_ps(1.0f), two = _mm_set1_ps(2.0f);
    const __m128 width = _mm_set1_ps(float(m_desc.width_px)), height = _mm_set1_ps(float(m_desc.height_px));
    const __m128 aspect = _mm_set1_ps(float(m_desc.width_px) / float(m_desc.height_px));
    const __m128 half = _mm_set1_ps(m_half_height);
    for (; i + 4 <= film.size(); i += 4) {
      const Vec2* f = &film[i];
      const __m128 fx = _mm_setr_ps(f[0].x, f[1].x, f[2].x, f[3].x);
      const __m128 fy = _mm_setr_ps(f[0].y, f[1].y, f[2].y, f[3].y);
      const __m128 sx = _mm_mul_ps(_mm_mul_ps(_mm_sub_ps(_mm_div_ps(_mm_mul_ps(two, fx), width), one), aspect), half);
      const __m128 sy = _mm_mul_ps(_mm_sub_ps(one, _mm_div_ps(_mm_mul_ps(two, fy), height)), half);
      __m128 d[3];
      for (int c = 0; c < 3; ++c)
        d[c] = _mm_add_ps(_mm_add_ps(_mm_set1_ps(m_forward[c]), _mm_mul_ps(sx, _mm_set1_ps(m_right[c]))),
                          _mm_mul_ps(sy, _mm_set1_ps(m_up[c])));
      const __m128 dot = _mm_add_ps(_mm_add_ps(_mm_mul_ps(d[0], d[0]), _mm_mul_ps(d[1], d[1])), _mm_mul_ps(d[2], d[2]));
      const __m128 inv = _mm_div_ps(one, _mm_sqrt_ps(dot));
      alignas(16) float out[3][4];
      for (int c = 0; c < 3; ++c) _mm_store_ps(out[c], _mm_mul_ps(d[c], inv));
      for (int k = 0; k < 4; ++k) {
        Ray& r = rays[i + k];
        r = Ray{};
        r.o = m_desc.position;
        r.d = Vec3(out[0][k], out[1][k], out[2][k]);
      }
    }
  }
#endif
  for (; i < film.size(); ++i) rays[i] = generate_ray(film[i]);
}

}  // namespace radiant
