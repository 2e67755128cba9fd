#include "integrators/sh_control_variate.h"

#include "bsdfs/lambert.h"
#include "lights/environment.h"

namespace radiant {

const EnvironmentSh* sh_control_variate(const Light& light) {
  const auto* env = dynamic_cast<const EnvironmentLight*>(&light);
  return env ? env->sh_projection() : nullptr;
}

bool sh_control_variate_applies(const Light& light, const Bsdf& bsdf) {
  return sh_control_variate(light) && dynamic_cast<const Lambert*>(&bsdf) != nullptr;
}

Vec3d sh_unshadowed_reflection(const EnvironmentSh& sh, const SurfaceHit& hit) {
  const Vec3d rho_over_pi = Vec3d(hit.bsdf->diffuse_albedo()) * (1.0 / std::numbers::pi);
  return rho_over_pi * sh.irradiance(glm::normalize(Vec3d(hit.ns)));
}

}  // namespace radiant
