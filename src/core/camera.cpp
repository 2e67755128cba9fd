#include <radiant/camera.h>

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

}  // namespace radiant
