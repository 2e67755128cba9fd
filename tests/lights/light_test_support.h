// Shared checks for the light tests: ray casts against the lights' analytic
// geometry (to build the LightHit a BSDF ray would report), a chi-square
// test of sample_li against pdf_li that first magnifies the light's cone of
// directions (so that tiny and distant lights fill the histogram), the
// sample/pdf consistency check and E[1/pdf] = solid angle.
#pragma once

#include <radiant/light.h>

#include "support/stats.h"

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace radiant::test {

// Where the ray o + t d (d unit) first hits the light's surface, as the
// LightHit the integrator would build; nullopt on a miss.
using HitFunction = std::function<std::optional<LightHit>(Vec3 o, Vec3 d)>;

std::optional<LightHit> hit_sphere(Vec3 center, float radius, Vec3 o, Vec3 d);
// Triangle p0 p1 p2, either side; n is its counter-clockwise normal.
std::optional<LightHit> hit_triangle(Vec3 p0, Vec3 p1, Vec3 p2, Vec3 o, Vec3 d, int prim);
// The closest hit among triangles (3 positions per triangle), prim = index.
std::optional<LightHit> hit_triangles(const std::vector<Vec3>& tris, Vec3 o, Vec3 d);
// The two triangles SceneBuilder::quad_mesh makes of a parallelogram.
std::vector<Vec3> quad_triangles(Vec3 corner, Vec3 eu, Vec3 ev);

// A bijection between sampled directions wi and the directions w2 the
// chi-square histogram is taken over: forward(wi), and inverse(w2) with the
// Jacobian d(omega_wi)/d(omega_w2) (nullopt where w2 maps to nothing the
// light emits towards). The maps below parameterise the light's surface and
// spread it over the whole sphere, so the mapped density is smooth (or has
// its jumps on cell edges) and the test's Simpson integration is accurate:
// no density is ever tested against its own sampler's inverse.
struct MappedDirection {
  Vec3 wi;
  double jacobian;
  std::optional<LightHit> hit;  // the exact point on the light, where known
};
struct DirectionMap {
  std::function<std::optional<Vec3>(Vec3 wi)> forward;
  std::function<std::optional<MappedDirection>(Vec3 w2)> inverse;
};
// The identity (the histogram over plain directions).
DirectionMap identity_map();
// The cap of the sphere visible from p, uniform in area, spread over the
// sphere: z' = 1 - 2 (1 - cos(gamma)) / (1 - r/d), phi' = phi.
DirectionMap sphere_cap_map(Vec3 center, float radius, Vec3 p);
// The surface maps below spread a surface over the whole sphere with an
// eased coordinate, so that the mapped density vanishes at the poles and at
// the seams between triangles and is continuous everywhere.
// Triangle i of n (3 positions each) covers the i-th of n equal bands in z'.
// Seen from p; the triangles must not hide each other.
DirectionMap triangles_map(const std::vector<Vec3>& tris, Vec3 p);
// corner + s eu + t ev: z' from s, phi' = 2 pi t.
DirectionMap parallelogram_map(Vec3 corner, Vec3 eu, Vec3 ev, Vec3 p);
// A latitude-longitude environment's (u, v), linearly: z' = 1 - 2 v,
// phi' = 2 pi u.
DirectionMap latlong_map();

// A light whose samples are another light's Area samples but whose pdf is
// that light's Best pdf: chi-square tests must reject it (they can tell the
// two densities apart).
struct AreaSamplesBestPdf final : Light {
  const Light& light;
  explicit AreaSamplesBestPdf(const Light& l) : light(l) {}
  std::optional<LightSample> sample_li(const ShadingPoint& sp, Vec2 u, LightStrategy) const override {
    return light.sample_li(sp, u, LightStrategy::Area);
  }
  float pdf_li(const ShadingPoint& sp, Vec3 wi, const LightHit& h, LightStrategy) const override {
    return light.pdf_li(sp, wi, h, LightStrategy::Best);
  }
  bool is_delta() const override { return false; }
  float power() const override { return 1.0f; }
  std::string name() const override { return "area samples, best pdf"; }
};

// Chi-square test of light.sample_li(sp, ., strategy) against its pdf_li
// (at the hit that `hit` reports; 0 on a miss), in the mapped directions.
Chi2Result light_chi2(const Light& light, const ShadingPoint& sp, LightStrategy strategy, const HitFunction& hit,
                      const DirectionMap& map, Chi2Options options = {});

// For n samples: each sample that succeeds must reach the light (hit) at the
// distance it reports, and pdf_li there must equal the pdf it returned
// (relative tolerance tol on 1/pdf, plus inv_pdf_floor absolute, for
// samples near a silhouette where the area pdf dist^2/cos is
// ill-conditioned in float). Returns the number of successful samples.
int check_sample_pdf_consistency(const Light& light, const ShadingPoint& sp, LightStrategy strategy,
                                 const HitFunction& hit, int n, float tol = 2e-3f, float inv_pdf_floor = 0.0f);

// The estimate of E[1/pdf] (0 for failed samples) over n samples: the
// light's solid angle seen from sp.
Estimate inverse_pdf_estimate(const Light& light, const ShadingPoint& sp, LightStrategy strategy, int n,
                              uint64_t seed = 3);

}  // namespace radiant::test
