// Pinhole perspective and orthographic cameras. Film coordinates are in
// pixels: (0, 0) is the top-left corner of the top-left pixel, x grows to the
// right and y downwards. Image right is normalize(forward x up).
#pragma once

#include <radiant/math.h>

#include <span>

namespace radiant {

enum class Projection { Perspective, Orthographic };

struct CameraDesc {
  Projection projection = Projection::Perspective;
  Vec3 position{0, 0, 1};
  Vec3 look_at{0, 0, 0};
  Vec3 up{0, 1, 0};
  float fov_y_degrees = 40.0f;  // perspective
  float height = 2.0f;          // orthographic: world-space height of the view
  int width_px = 512;
  int height_px = 512;
};

class Camera {
 public:
  Camera() = default;
  explicit Camera(const CameraDesc& desc);

  // The ray through film position `film` (pixels), direction normalised.
  Ray generate_ray(Vec2 film) const;
  // rays[i] = generate_ray(film[i]) to the bit, four at a time (the
  // divisions and the square root are IEEE operations in any width).
  void generate_rays(std::span<const Vec2> film, std::span<Ray> rays) const;
  int width() const { return m_desc.width_px; }
  int height() const { return m_desc.height_px; }
  const CameraDesc& desc() const { return m_desc; }
  Vec3 position() const { return m_desc.position; }
  Vec3 forward() const { return m_forward; }

 private:
  CameraDesc m_desc;
  Vec3 m_forward{0, 0, -1}, m_right{1, 0, 0}, m_up{0, 1, 0};
  float m_half_height = 1.0f;  // of the image plane at distance 1 (or world units, ortho)
};

}  // namespace radiant
