// The point-light limit the sphere light's "intensity" promises: a sphere of
// fixed intensity I (radiance I / (pi r^2)) converges, as its radius
// shrinks, to the point light's closed forms under Lambert and Phong.
#include <gtest/gtest.h>

#include "integrators/estimator_support.h"

#include <cmath>
#include <cstdio>

namespace radiant::test {
namespace {

double deg(double d) { return d * M_PI / 180.0; }

struct LimitSetup {
  double I = 2.0, d = 1.5, theta_l = deg(35), alpha = deg(6);
  glm::dvec3 light_dir() const { return {std::sin(theta_l), std::cos(theta_l), 0.0}; }
  // The view direction: the light's mirror direction rotated by alpha
  // about the z axis (towards the normal).
  glm::dvec3 view_dir() const {
    const double t = theta_l - alpha;
    return {-std::sin(t), std::cos(t), 0.0};
  }
  std::string scene(const std::string& material, double radius) const {
    std::ostringstream os;
    os.precision(17);
    os << "{" << pixel_camera(view_dir()) << R"(, "materials": {"m": )" << material << R"(}, "shapes": [)"
       << receiver_quad({0, 1, 0}, "m", 0.02) << R"(], "lights": [{"type": "sphere", "center": )"
       << json_vec(d * light_dir()) << R"(, "radius": )" << radius << R"(, "intensity": )" << I << "}]}";
    return os.str();
  }
};

const double kRadii[] = {0.3, 0.15, 0.075, 0.0375, 0.01, 1e-4};

TEST(EstimatorLimits, ShrinkingSphereLightOnLambertIsExactlyThePointLight) {
  // A sphere fully above the horizon has intensity pi r^2 L in every
  // direction, so under Lambert the point-light value holds at every radius.
  const LimitSetup s;
  const double rho = 0.7, expected = rho / M_PI * s.I * std::cos(s.theta_l) / (s.d * s.d);
  for (double r : kRadii) {
    const Scene scene = scene_from_json(s.scene(R"({"type": "lambert", "albedo": 0.7})", r));
    for (Estimator e : {Estimator::Light, Estimator::Mis, Estimator::LightArea}) {
      const Estimate est = render_estimate(scene, estimator_options(e, 20000, SamplerType::Independent, 5));
      std::printf("  lambert r %-8g %-10s error %+.3e (stderr %.1e)\n", r, to_string(e).c_str(), est.mean - expected,
                  est.stderr_);
      EXPECT_TRUE(render_t_test(est, expected, 1e-4).passed) << "r " << r << " " << to_string(e);
      EXPECT_LT(est.stderr_, 0.02 * expected);
    }
  }
}

TEST(EstimatorLimits, ShrinkingSphereLightOnPhongConvergesToThePointLight) {
  // Normalized Phong: L = (I / d^2) cos(theta_l) (kd / pi + ks (p+2)/(2 pi) cos(alpha)^p).
  const LimitSetup s;
  const double kd = 0.3, ks = 0.6, p = 30;
  const double expected = s.I / (s.d * s.d) * std::cos(s.theta_l) *
                          (kd / M_PI + ks * (p + 2) / (2 * M_PI) * std::pow(std::cos(s.alpha), p));
  const std::string material =
      R"({"type": "phong", "diffuse": 0.3, "specular": 0.6, "exponent": 30, "variant": "normalized"})";
  for (Estimator e : {Estimator::Light, Estimator::Mis}) {
    std::vector<double> err, se;
    for (double r : kRadii) {
      const Scene scene = scene_from_json(s.scene(material, r));
      const Estimate est = render_estimate(scene, estimator_options(e, 20000, SamplerType::Independent, 5));
      err.push_back(std::abs(est.mean - expected));
      se.push_back(est.stderr_);
      std::printf("  phong   r %-8g %-10s |error| %.3e (stderr %.1e, relative %.2e)\n", r, to_string(e).c_str(),
                  err.back(), est.stderr_, err.back() / expected);
      if (r < 0.02) {
        EXPECT_TRUE(render_t_test(est, expected, 1e-4).passed) << "r " << r << " " << to_string(e);
      }
    }
    // A finite sphere blurs the lobe: at the largest radii the difference
    // is far outside the noise, and it falls as the radius shrinks.
    EXPECT_GT(err[0], 10 * se[0]);
    EXPECT_GT(err[1], 4 * se[1]);
    EXPECT_LT(err[1], err[0]);
    EXPECT_LT(err[2], err[1]);
    EXPECT_LT(err[3], std::max(err[2], 4 * se[3]));
    EXPECT_LT(err.back(), 4 * se.back() + 1e-6 * expected);
  }
}

}  // namespace
}  // namespace radiant::test
