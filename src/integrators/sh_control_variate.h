// The approximate control variate for a textured environment over a Lambert
// receiver (`--estimator cv`, docs/estimators.md): the stand-in integrand is
// G(wi) = the map's order-2 spherical-harmonics projection with its bright
// texels apart (lights/environment_sh.h; Ramamoorthi and Hanrahan 2001),
// whose unshadowed integral against the Lambert lobe,
// U_G = (rho / pi) int G max(0, n . wi) dwi, is exact in closed form. With
// light samples wi_j of density p_j the estimator of control_variates.h
// becomes
//   X = (1/n) sum_j [ beta_j U_G + (F_j V_j - beta_j H_j) ],
//   F_j = f L cos / p_j,  H_j = f G cos / p_j,
// unbiased for any beta_j independent of sample j, because E[H_j] = U_G where
// p_j > 0 wherever G cos != 0 above the normal (EnvironmentLight::control():
// a map with no zero-luminance texel) and the hemisphere is the shading
// normal's alone (control_variates.cpp asks closed_form_matches_sampling, as
// for a constant environment: only where ns == ng to round-off).
#pragma once

#include <radiant/integrator.h>

namespace radiant {

class EnvironmentLight;

// The light as a textured environment with a control (EnvironmentLight::
// control()), or null.
const EnvironmentLight* sh_control_variate(const Light& light);
// Whether the light has an SH control variate on this material (Lambert).
bool sh_control_variate_applies(const Light& light, const Bsdf& bsdf);
// U_G at the hit (W/(m^2 sr) per channel): rho / pi times G's irradiance
// about the shading normal.
Vec3d sh_unshadowed_reflection(const EnvironmentLight& env, const SurfaceHit& hit);
// G(wi) at the hit for the world direction wi of a light sample of radiance li.
Vec3d sh_control_radiance(const EnvironmentLight& env, const SurfaceHit& hit, Vec3 wi, Rgb li);

}  // namespace radiant
