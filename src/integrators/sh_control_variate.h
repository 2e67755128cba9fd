// The approximate control variate for a textured environment over a Lambert
// receiver (`--estimator cv`, docs/estimators.md): the stand-in integrand is
// G = the map's order-2 spherical-harmonics projection with its bright
// texels apart, plus those texels themselves (lights/environment_sh.h;
// Ramamoorthi and Hanrahan 2001), whose unshadowed integrals against the
// Lambert lobe are exact in closed form: U_rest for the projection, U_c per
// bright cluster c wholly above the horizon. With light samples wi_j of
// density p_j, F_j = f L cos / p_j, and H_j = f rest(wi_j) cos / p_j,
//   X = (1/n) sum_j [ F_j V_j + beta_j (U_rest - H_j) ]
//     + sum_c V(a_c) (1/n) sum_j (U_c - [j in c] F_j),
// beta_j the leave-one-out visibility of control_variates.h over the samples
// outside the clusters, V(a_c) the visibility of cluster c's axis: both are
// independent of sample j, and E[H_j] = U_rest, E[[j in c] F_j] = U_c, so X
// is unbiased. That needs p_j > 0 wherever G cos != 0 above the normal (the
// samples come from a defensive mixture, sh_sample) and the shading
// normal's hemisphere (control_variates.cpp asks
// closed_form_matches_sampling, as for a constant environment: only where
// ns == ng to round-off).
#pragma once

#include <radiant/integrator.h>

#include <array>
#include <optional>

namespace radiant {

class EnvironmentLight;

// The light as a textured environment with a control (EnvironmentLight::
// control()), or null.
const EnvironmentLight* sh_control_variate(const Light& light);
// Whether the light has an SH control variate on this material (Lambert).
bool sh_control_variate_applies(const Light& light, const Bsdf& bsdf);
// U_rest at the hit (W/(m^2 sr) per channel): rho / pi times the rest's
// irradiance about the shading normal.
Vec3d sh_unshadowed_reflection(const EnvironmentLight& env, const SurfaceHit& hit);

// One sample of the control variate's density: with probability 1/2 the
// environment's own importance sampling (Best), else cosine-weighted about
// the shading normal, u.x choosing and then reused; pdf is the mixture's,
// p = (p_light + max(0, cos) / pi) / 2, which is positive over the whole
// hemisphere (so E[H] = U holds whatever the map's black texels) and keeps
// F and H bounded by 2 f L pi where the light density is low.
std::optional<LightSample> sh_sample(const EnvironmentLight& env, const SurfaceHit& hit, Vec2 u);

// One light sample (world direction wi, f cos, density pdf): H, and the
// bright cluster wholly above the horizon that wi falls in (-1 if none).
struct ShDraw {
  Vec3d h{0.0};
  int cluster = -1;
};
ShDraw sh_draw(const EnvironmentLight& env, const SurfaceHit& hit, Vec3 wi, Rgb f_cos, float pdf);

// The clusters' terms: per cluster c wholly above the horizon, its axis and
// the coefficient U_c - (1/n) sum_{j in c} F_j of the axis's visibility,
// given in_cluster[c] = sum_{j in c} F_j over the n samples.
constexpr int kShClusters = 4;  // EnvironmentLight::kMaxSuns
struct ShClusterTerms {
  std::array<Vec3, kShClusters> wi;
  std::array<Vec3d, kShClusters> coefficient;
  int count = 0;
};
ShClusterTerms sh_cluster_terms(const EnvironmentLight& env, const SurfaceHit& hit,
                                const std::array<Vec3d, kShClusters>& in_cluster, int n);
// The clusters' terms and the probe's, V(axis) (U_c - (1/n) sum_{j in c} F_j)
// per cluster and V(ns) probe: their shadow rays traced, or deferred when
// `deferred` is given (then only what is visible now is returned).
Rgb sh_cluster_estimate(const Scene& scene, bool shadows, const EnvironmentLight& env, int k, const SurfaceHit& hit,
                        const std::array<Vec3d, kShClusters>& in_cluster, int n, Rgb probe, ShadowQueue* deferred);

}  // namespace radiant
