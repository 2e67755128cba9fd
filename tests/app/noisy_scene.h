// A small scene with Monte Carlo noise in every pixel (an area light, a
// glossy lobe, a point light), so that a sample drawn from the wrong place or
// added in the wrong order changes the pixels: the determinism, shard and
// merge tests render it.
#pragma once

#include <string>

namespace radiant::test {

inline std::string noisy_scene(int width, int height) {
  return R"({
  "camera": {"position": [0, 1, 3.2], "look_at": [0, 0.8, 0], "fov_y": 45, "resolution": [)" +
         std::to_string(width) + ", " + std::to_string(height) + R"(]},
  "materials": {
    "white": {"type": "lambert", "albedo": 0.7},
    "glossy": {"type": "phong", "diffuse": 0.2, "specular": 0.5, "exponent": 30}
  },
  "shapes": [
    {"type": "quad", "corner": [-2, 0, -2], "edge_u": [0, 0, 4], "edge_v": [4, 0, 0], "material": "white"},
    {"type": "sphere", "center": [-0.4, 0.5, 0], "radius": 0.5, "material": "glossy"},
    {"type": "sphere", "center": [0.6, 0.35, 0.3], "radius": 0.35, "material": "white"}
  ],
  "lights": [
    {"type": "quad", "corner": [-0.5, 2, -0.5], "edge_u": [1, 0, 0], "edge_v": [0, 0, 1], "radiance": 5},
    {"type": "point", "position": [1, 1.5, 1], "intensity": 1}
  ]
})";
}

}  // namespace radiant::test
