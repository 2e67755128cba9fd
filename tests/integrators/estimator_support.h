// Scene snippets and options shared by the estimator tests: a 1x1-pixel
// orthographic camera looking at a small receiver at the origin, so one
// pixel is one shading point (to 1e-7 relative) and its mean and standard
// error feed the t-test.
#pragma once

#include <radiant/integrator.h>
#include <radiant/render.h>

#include "support/scene_support.h"
#include "support/stats.h"

#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>

namespace radiant::test {

inline const Estimator kUnbiasedEstimators[] = {Estimator::Uniform, Estimator::Cosine, Estimator::Bsdf,
                                                Estimator::Light,   Estimator::LightArea, Estimator::Mis};

inline std::string json_vec(glm::dvec3 v) {
  std::ostringstream os;
  os.precision(17);
  os << "[" << v.x << ", " << v.y << ", " << v.z << "]";
  return os.str();
}

// A 1x1 orthographic camera 3 m from the origin along `towards_camera`,
// footprint 1e-3 m.
inline std::string pixel_camera(glm::dvec3 towards_camera) {
  const glm::dvec3 d = glm::normalize(towards_camera);
  const glm::dvec3 up = std::abs(d.y) > 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
  return R"("camera": {"type": "orthographic", "position": )" + json_vec(3.0 * d) +
         R"(, "look_at": [0, 0, 0], "up": )" + json_vec(up) + R"(, "height": 0.001, "resolution": [1, 1]})";
}

// A 0.1 m square receiver centred at the origin with unit normal n (its
// edge_u x edge_v is n) and material `material`.
inline std::string receiver_quad(glm::dvec3 n, const std::string& material, double size = 0.1) {
  n = glm::normalize(n);
  const glm::dvec3 a = std::abs(n.x) > 0.9 ? glm::dvec3(0, 1, 0) : glm::dvec3(1, 0, 0);
  const glm::dvec3 eu = glm::normalize(glm::cross(n, a)) * size;
  const glm::dvec3 ev = glm::cross(n, eu);  // eu x ev = |eu|^2 n... ordered so that eu x ev ~ n
  const glm::dvec3 corner = -0.5 * (eu + ev);
  return R"({"type": "quad", "corner": )" + json_vec(corner) + R"(, "edge_u": )" + json_vec(eu) +
         R"(, "edge_v": )" + json_vec(ev) + R"(, "material": ")" + material + R"("})";
}

inline RenderOptions estimator_options(Estimator e, int spp, SamplerType sampler = SamplerType::Independent,
                                       uint64_t seed = 1) {
  RenderOptions o;
  o.estimator = e;
  o.spp = spp;
  o.sampler = sampler;
  o.seed = seed;
  o.quiet = true;
  return o;
}

// t_test for a render: float round-off in the accumulation leaves a spread
// of ~1e-10 on zero-variance estimators; below 1e-7 relative the estimate
// counts as exact and must match to 1e-5 relative.
inline TTestResult render_t_test(Estimate e, double expected, double alpha) {
  if (e.stderr_ <= 1e-7 * std::abs(e.mean)) e.stderr_ = 0.0;
  return t_test(e, expected, alpha);
}

// render_pixel for the estimator tests: also checks that pixel (0, 0) is
// finite and that no sample was non-finite (the header's nonfinite_samples).
inline Estimate render_estimate(const Scene& scene, const RenderOptions& options) {
  const Image image = render(scene, options, {"stderr"});
  EXPECT_EQ(image.metadata.at("nonfinite_samples"), "0") << to_string(options.estimator);
  Estimate e;
  e.n = static_cast<size_t>(options.spp);
  e.mean = image.at(0, 0, 0);
  e.stderr_ = image.at(image.channel("stderr.R"), 0, 0);
  EXPECT_TRUE(std::isfinite(e.mean) && std::isfinite(e.stderr_)) << to_string(options.estimator);
  return e;
}

// A fresh, empty temporary directory for files a test writes.
inline std::filesystem::path test_temp_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("radiant_estimator_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// A 4 m Lambert floor (albedo 0.8) seen from above at 16x16 pixels, lit
// only by a tilted 0.8 x 0.67 m quad light of radiance 4 that many floor
// points see at grazing angles; nothing occludes it.
inline const char* kTiltedQuadLightFloor = R"({
    "camera": {"position": [0, 1.5, 2.5], "look_at": [0, 0, 0], "fov_y": 40, "resolution": [16, 16]},
    "materials": {"m": {"type": "lambert", "albedo": 0.8}},
    "shapes": [{"type": "quad", "corner": [-2, 0, 2], "edge_u": [4, 0, 0], "edge_v": [0, 0, -4], "material": "m"}],
    "lights": [{"type": "quad", "corner": [-0.4, 1.2, -0.3], "edge_u": [0.8, 0, 0], "edge_v": [0, 0.3, 0.6],
                "radiance": 4}]})";

}  // namespace radiant::test
