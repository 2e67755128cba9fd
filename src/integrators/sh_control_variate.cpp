#include "integrators/sh_control_variate.h"

#include "bsdfs/lambert.h"
#include "lights/environment.h"

#include <numbers>

namespace radiant {

const EnvironmentLight* sh_control_variate(const Light& light) {
  const auto* env = dynamic_cast<const EnvironmentLight*>(&light);
  return env && env->control() ? env : nullptr;
}

bool sh_control_variate_applies(const Light& light, const Bsdf& bsdf) {
  return sh_control_variate(light) && dynamic_cast<const Lambert*>(&bsdf) != nullptr;
}

static_assert(EnvironmentLight::kMaxSuns <= kShClusters);

namespace {
Vec3d shading_normal(const SurfaceHit& hit) { return glm::normalize(Vec3d(hit.ns)); }
}  // namespace

Vec3d sh_unshadowed_reflection(const EnvironmentLight& env, const SurfaceHit& hit) {
  const Vec3d rho_over_pi = Vec3d(hit.bsdf->diffuse_albedo()) * (1.0 / std::numbers::pi);
  return rho_over_pi * env.control()->rest().irradiance(shading_normal(hit));
}

ShDraw sh_draw(const EnvironmentLight& env, const SurfaceHit& hit, Vec3 wi, Rgb f_cos, float pdf) {
  const EnvironmentControl& control = *env.control();
  return {Vec3d(f_cos) * control.rest().radiance(Vec3d(wi)) / double(pdf),
          control.cluster_above(env.texel_index(wi), shading_normal(hit))};
}

ShClusterTerms sh_cluster_terms(const EnvironmentLight& env, const SurfaceHit& hit,
                                const std::array<Vec3d, kShClusters>& in_cluster, int n) {
  const EnvironmentControl& control = *env.control();
  const Vec3d normal = shading_normal(hit);
  const Vec3d rho_over_pi = Vec3d(hit.bsdf->diffuse_albedo()) * (1.0 / std::numbers::pi);
  ShClusterTerms terms;
  for (size_t c = 0; c < control.cluster_count(); ++c) {
    if (!control.above(c, normal)) continue;
    const Vec3d u = rho_over_pi * control.irradiance(c, normal);
    terms.wi[size_t(terms.count)] = Vec3(control.axis(c));
    terms.coefficient[size_t(terms.count)] = u - in_cluster[c] / double(n);
    ++terms.count;
  }
  return terms;
}

}  // namespace radiant
