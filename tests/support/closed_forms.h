// Closed forms the estimator tests compare renders with (formulas from
// /work/shared/CLOSED_FORMS.md, each cited below). All in double precision;
// irradiance E in W/m^2 per unit radiance L unless a radiance is passed.
#pragma once

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include <vector>

namespace radiant::test {

using DVec3 = glm::dvec3;

// Irradiance at a receiver from a uniform spherical emitter of radiance L,
// radius R, centre at distance d > R, theta the angle between the normal
// and the direction to the centre. Fully above the horizon pi L sin^2(s)
// cos(theta), fully below 0, straddling it Snyder 1996's horizon-clipped
// form (sin s = R / d).
double sphere_irradiance(double L, double R, double d, double theta);

// Clips a polygon to the half-space n . (p - x) >= 0 (Sutherland-Hodgman on
// one plane).
std::vector<DVec3> clip_polygon_to_horizon(const std::vector<DVec3>& polygon, DVec3 x, DVec3 n);

// Irradiance at x (normal n, unit) from a polygon of uniform radiance L by
// Lambert's formula (Lambert 1760; Arvo 1994) after clipping the polygon to
// the receiver's horizon: E = (L/2) |sum_i Theta_i (n . Gamma_i)|. Both
// sides of the polygon are treated as emitting: callers check one-sidedness.
double polygon_irradiance(double L, const std::vector<DVec3>& polygon, DVec3 x, DVec3 n);

// Directional albedo of the normalized Phong lobe (p+2)/(2 pi) max(0, r.e)^p
// with the cosine factor, for integer p >= 1 at view angle theta
// (CLOSED_FORMS.md, from the lune integrals M_m and Wallis' W_m).
double normalized_phong_albedo(int p, double theta);

// Irradiance on a plane tilted by theta from +y under an environment of
// radiance L in the upper hemisphere (y > 0) and 0 below: pi L (1 + cos) / 2.
double upper_half_environment_irradiance(double L, double theta);

}  // namespace radiant::test
