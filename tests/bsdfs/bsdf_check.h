// Shared checks for the BSDF tests: directions from angles, deterministic
// quadrature of the directional albedo, chi-square tests of sample() against
// pdf() (plain, or zoomed onto a sharp lobe), and the sample/pdf/eval
// agreement check.
#pragma once

#include <radiant/bsdf.h>

#include "bsdfs/diffuse_lobe.h"

#include "support/stats.h"

#include <gtest/gtest.h>

#include <functional>
#include <memory>

namespace radiant::test {

// The unit direction at polar angle theta and azimuth phi (degrees) in the
// local frame (normal +z).
Vec3 direction_deg(double theta, double phi = 0.0);

// int f(wo, wi) cos(theta_i) dwi over the upper hemisphere by a midpoint rule
// in polar coordinates about `axis` (theta = pi t^2 with t uniform, so that
// sharp lobes about the axis are resolved), per channel, in double.
Vec3d directional_albedo(const Bsdf& bsdf, Vec3 wo, Vec3 axis, int n_theta = 1024, int n_phi = 512);
// The same for a function g(wi) (already including any cosine).
double integrate_sphere(const std::function<double(Vec3)>& g, Vec3 axis, int n_theta, int n_phi);

// Chi-square of sample(wo, ...) against pdf(wo, .) over the upper
// hemisphere, mapped onto the whole sphere with a constant Jacobian
// (z -> 2 z - 1) so that the horizon is a point; samples that fail or fall
// below the horizon count as failed.
Chi2Result chi2_bsdf(const Bsdf& bsdf, Vec3 wo, const Chi2Options& options);
// The same, then the cap of directions within cap_angle (radians) of the
// mapped `axis` zoomed onto the sphere ((1 - cos) -> 2 (1 - cos) / (1 -
// cos(cap)), again a constant Jacobian); samples outside the cap count as
// failed. A sharp lobe then spreads over the whole grid and the test keeps
// its power. cap_angle >= pi means no zoom.
Chi2Result chi2_bsdf_zoomed(const Bsdf& bsdf, Vec3 wo, Vec3 axis, double cap_angle, const Chi2Options& options);

// Chi-square of sample() against pdf() for a diffuse + lobe BSDF (Phong,
// Blinn-Phong) built by `make(variant, exponent)`: the normalized variant
// over exponents 1, 10, 100 at 0, 30, 60 and 85 degrees, the other variants
// (which differ only in the lobe's weight) at exponent 10, 30 and 85 degrees.
void expect_phong_lobe_chi2(const std::function<std::unique_ptr<Bsdf>(PhongVariant, float)>& make);

// f(wo, wi) == f(wi, wo) (relative 1e-5) for 500 hashed pairs of
// directions up to 89 degrees; `salt` and salt + 1 seed the two directions.
void expect_reciprocal(const Bsdf& bsdf, uint32_t salt);

// Every sample's pdf and f equal pdf() and eval() queried afterwards
// (relative 1e-4), its direction is above the horizon and unit length; and
// the samples' mean of f cos / pdf matches a quadrature of f cos (which
// does not involve pdf() or sample()), so a pdf that is not the density the
// samples follow fails even when sample() reports it faithfully.
void expect_sample_consistent(const Bsdf& bsdf, Vec3 wo, int count = 20000);

// Mean of f cos / pdf over sample() (the Monte Carlo directional albedo,
// channel `channel`), with its standard error.
Estimate sampled_albedo(const Bsdf& bsdf, Vec3 wo, size_t n, int channel = 0, uint64_t seed = 3);

}  // namespace radiant::test

#include <radiant/scene.h>

namespace radiant::test {

// The closed-form point-light set-up of the Phong-family tests: a tiny quad
// through the origin whose normal n = (sin 35, 0, cos 35) is tilted about y,
// seen along -z by a 1x1 orthographic camera at (0, 0, 3), 1e-20 high: every
// camera ray has the same direction and its origin moves by less than half
// an ulp of the quad's vertex coordinates, so the hit, its barycentrics and
// every value computed from them are bit-identical whatever the jitter and
// the pixel has no variance,
// lit by a point light of intensity 1 at distance 2 in direction l (world).
// `material` is the material's JSON.
Scene tilted_quad_scene(const std::string& material, Vec3d l);
// The same quad tilted by tilt_deg (so the viewer is tilt_deg off its
// normal, its tangent (cos, 0, -sin) in the plane of view) under the lights
// of `lights` (JSON array elements).
Scene tilted_quad_scene(const std::string& material, const std::string& lights, double tilt_deg);
inline Vec3d tilted_quad_normal() { return {std::sin(35.0 * M_PI / 180.0), 0.0, std::cos(35.0 * M_PI / 180.0)}; }
// Rotation of v about the unit axis k by angle a (radians), in double.
Vec3d rotate(Vec3d v, Vec3d k, double a);

}  // namespace radiant::test

#include <radiant/integrator.h>

namespace radiant::test {

// A white furnace: the tilted quad (viewer view_deg off its normal) under a
// constant environment of radiance 1, rendered with the independent sampler
// and `estimator`; the pixel (red channel) estimates the directional albedo.
Estimate white_furnace(const std::string& material, double view_deg, int spp, Estimator estimator = Estimator::Mis,
                       int channel = 0);
// The same with the quad's material replaced by `bsdf` (not owned), for
// terms that no scene parameter isolates.
Estimate white_furnace(const Bsdf& bsdf, double view_deg, int spp, Estimator estimator = Estimator::Mis);

}  // namespace radiant::test

#include <radiant/film.h>

namespace radiant::test {

// A unit sphere of material `material` (JSON; `shape_extra` is appended to
// the shape's JSON, e.g. a tangent) seen from (0, 0, 5) in a 64x64 image
// (fov 15) with a point light at the camera: the highlight sits at the
// image centre, where the sphere's default tangent is +x.
Image highlight_image(const std::string& material, const std::string& shape_extra = "");
// The extent (pixels at or above half the peak, red channel) along the row
// and along the column through the brightest pixel.
std::pair<int, int> highlight_extent(const Image& image);

}  // namespace radiant::test
