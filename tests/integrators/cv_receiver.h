// The receiver of the control-variate tests (estimator_cv_test.cpp,
// estimator_cv_adaptive_test.cpp): a point at the origin, normal +y, under a
// quad, triangle-mesh or sphere light, with an opaque half-plane as the
// occluder, and references for it by quadrature (not by
// src/integrators/analytic*.cpp).
#pragma once

#include "integrators/estimator_support.h"
#include "support/closed_forms.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <string>

namespace radiant::test::cv_receiver {
using Integrand = std::function<double(DVec3 u)>;  // f cos over solid angle, without L

// The receiver at the origin, normal +y, seen from `kView`.
inline const DVec3 kView = glm::normalize(DVec3(-1.0, 0.4, 0.2));
inline constexpr double kOccluderHeight = 0.5;

// A 1x1 orthographic camera with a 1e-6 m footprint: every sample shades the
// same point to float precision.
inline std::string point_camera() {
  return R"("camera": {"type": "orthographic", "position": )" + json_vec(3.0 * kView) +
         R"(, "look_at": [0, 0, 0], "up": [0, 1, 0], "height": 1e-6, "resolution": [1, 1]})";
}

// An opaque horizontal half-plane at y = 0.5 covering x >= x0 (the camera's
// ray passes it at x ~ -1.25).
inline std::string occluder(double x0) {
  return R"({"type": "quad", "corner": )" + json_vec({x0, kOccluderHeight, -3.0}) + R"(, "edge_u": )" +
         json_vec({0.0, 0.0, 6.0}) + R"(, "edge_v": )" + json_vec({3.0 - x0, 0.0, 0.0}) +
         R"(, "material": "occluder"})";
}
inline bool blocked(DVec3 u, double x0) { return u.y > 0.0 && kOccluderHeight * u.x / u.y >= x0; }

struct Material {
  const char* json;
  Integrand f_cos;  // f(wo, u) max(0, n.u)
};
inline Material lambert() {
  return {R"({"type": "lambert", "albedo": 0.8})", [](DVec3 u) { return 0.8 / M_PI * std::max(0.0, u.y); }};
}
inline Material phong() {
  const DVec3 n(0, 1, 0), r = 2.0 * glm::dot(n, kView) * n - kView;
  return {R"({"type": "phong", "diffuse": 0.3, "specular": 0.5, "exponent": 6, "variant": "normalized"})",
          [r](DVec3 u) {
            const double spec = 0.5 * 8.0 / (2.0 * M_PI) * std::pow(std::max(0.0, glm::dot(r, u)), 6.0);
            return (0.3 / M_PI + spec) * std::max(0.0, u.y);
          }};
}

inline std::string scene_json(const Material& m, const std::string& lights, double x0) {
  return "{" + point_camera() + R"(, "materials": {"m": )" + m.json +
         R"(, "occluder": {"type": "lambert", "albedo": 0.5}}, "shapes": [)" + receiver_quad({0, 1, 0}, "m") + ", " +
         occluder(x0) + R"(], "lights": [)" + lights + "]}";
}

// The light rectangle x in [0.1, 0.7], z in [-0.4, 0.2] at y = 1, emitting
// downwards; from the origin the occluder hides its part x >= 2 x0.
inline constexpr double kXa = 0.1, kXb = 0.7, kZa = -0.4, kZb = 0.2, kL = 3.0;
inline std::string quad_light() {
  return R"({"type": "quad", "corner": [0.1, 1, -0.4], "edge_u": [0.6, 0, 0], "edge_v": [0, 0, 0.6], "radiance": 3})";
}
inline std::string mesh_light() {
  const auto dir = test_temp_dir("cv_mesh_light");
  std::ofstream obj(dir / "rect.obj");
  // Counter-clockwise seen from below: the normal points down.
  obj << "v 0.1 1 -0.4\nv 0.7 1 -0.4\nv 0.7 1 0.2\nv 0.1 1 0.2\nf 1 2 3\nf 1 3 4\n";
  return R"({"type": "mesh", "file": ")" + (dir / "rect.obj").string() + R"(", "radiance": 3})";
}
// Midpoint quadrature of L g over the visible part of the rectangle.
inline double rectangle_reference(const Integrand& g, double x0) {
  const double xb = std::min(kXb, 2.0 * x0);
  if (xb <= kXa) return 0.0;
  const int n = 600;
  double sum = 0.0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const DVec3 p(kXa + (i + 0.5) / n * (xb - kXa), 1.0, kZa + (j + 0.5) / n * (kZb - kZa));
      const double r2 = glm::dot(p, p);
      const DVec3 u = p / std::sqrt(r2);
      sum += g(u) * u.y / r2;  // the light's cosine is u.y
    }
  return kL * sum * (xb - kXa) * (kZb - kZa) / (double(n) * n);
}

// A sphere light of radiance 3 at (0.4, 1, -0.1), radius 0.25.
inline const DVec3 kCentre(0.4, 1.0, -0.1);
inline constexpr double kRadius = 0.25;
inline std::string sphere_light(DVec3 centre = kCentre) {
  return R"({"type": "sphere", "center": )" + json_vec(centre) + R"(, "radius": 0.25, "radiance": 3})";
}
// Midpoint quadrature of L g over the visible directions of the sphere's cone.
inline double sphere_reference(const Integrand& g, double x0, DVec3 centre = kCentre) {
  const double d = glm::length(centre), cos_s = std::sqrt(1.0 - kRadius * kRadius / (d * d));
  const DVec3 w = centre / d;
  const DVec3 a = glm::normalize(glm::cross(w, DVec3(1, 0, 0))), b = glm::cross(w, a);
  const int n = 1500;
  double sum = 0.0;
  for (int i = 0; i < n; ++i) {
    const double c = cos_s + (i + 0.5) / n * (1.0 - cos_s), s = std::sqrt(1.0 - c * c);
    for (int j = 0; j < n; ++j) {
      const double phi = (j + 0.5) / n * 2.0 * M_PI;
      const DVec3 u = c * w + s * (std::cos(phi) * a + std::sin(phi) * b);
      if (!blocked(u, x0)) sum += g(u);
    }
  }
  return kL * sum * (1.0 - cos_s) * 2.0 * M_PI / (double(n) * n);
}

// Occluder edges: beyond the light (lit), before it (shadowed), across it.
struct Occlusion {
  double x0;
  const char* what;
};
inline const Occlusion kLit{1.0, "fully lit"}, kShadowed{-0.5, "fully shadowed"}, kPenumbra{0.2, "penumbra"};

}  // namespace radiant::test::cv_receiver
