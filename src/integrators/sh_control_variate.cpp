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

Vec3d sh_unshadowed_reflection(const EnvironmentLight& env, const SurfaceHit& hit) {
  const Vec3d rho_over_pi = Vec3d(hit.bsdf->diffuse_albedo()) * (1.0 / std::numbers::pi);
  return rho_over_pi * env.control()->irradiance(glm::normalize(Vec3d(hit.ns)));
}

Vec3d sh_control_radiance(const EnvironmentLight& env, const SurfaceHit& hit, Vec3 wi, Rgb li) {
  return env.control()->radiance(Vec3d(wi), glm::normalize(Vec3d(hit.ns)), env.texel_index(wi), li);
}

}  // namespace radiant
