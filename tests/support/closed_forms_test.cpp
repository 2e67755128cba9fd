// The one closed form of closed_forms.h that no worked example pins down:
// the upper-half environment, against a quadrature of its definition.
#include "support/closed_forms.h"

#include <gtest/gtest.h>

#include <cmath>

namespace radiant::test {
namespace {

TEST(ClosedForms, UpperHalfEnvironmentMatchesQuadrature) {
  // E = int L max(0, n.w) over the directions w with w.y > 0, n tilted by
  // theta from +y about z; midpoint rule in cos and azimuth about n.
  const int nc = 1000, np = 1000;
  for (double theta : {0.0, 0.6, M_PI / 2, 2.3, M_PI}) {
    const DVec3 n(std::sin(theta), std::cos(theta), 0.0);
    const DVec3 t = glm::normalize(glm::cross(n, DVec3(0, 0, 1))), b = glm::cross(n, t);
    double sum = 0.0;
    for (int i = 0; i < nc; ++i) {
      const double c = (i + 0.5) / nc, s = std::sqrt(1.0 - c * c);
      for (int j = 0; j < np; ++j) {
        const double phi = 2.0 * M_PI * (j + 0.5) / np;
        const DVec3 w = c * n + s * std::cos(phi) * t + s * std::sin(phi) * b;
        if (w.y > 0.0) sum += c;
      }
    }
    const double e = 2.0 * 1.0 * sum * (1.0 / nc) * (2.0 * M_PI / np);
    EXPECT_NEAR(upper_half_environment_irradiance(2.0, theta), e, 2e-3) << theta;
  }
}

}  // namespace
}  // namespace radiant::test
