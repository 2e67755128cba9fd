// The approximate control variate for a textured environment over a Lambert
// receiver (`--estimator cv`, docs/estimators.md): the stand-in integrand is
// G(wi) = the map's order-2 spherical-harmonics projection
// (lights/environment_sh.h, Ramamoorthi and Hanrahan 2001), whose unshadowed
// integral against the Lambert lobe, U_G = (rho / pi) int G max(0, n . wi) dwi,
// is exact in closed form. With light samples wi_j of density p_j the
// control-variate estimator of control_variates.h becomes
//   X = (1/n) sum_j [ beta_j U_G + (F_j V_j - beta_j H_j) ],
//   F_j = f L cos / p_j,  H_j = f G cos / p_j,
// unbiased for any beta_j independent of sample j, because E[H_j] = U_G where
// p_j > 0 wherever G cos != 0 above the normal (EnvironmentLight: a map with
// no zero-luminance texel) and the hemisphere is the shading normal's alone
// (control_variates.cpp asks closed_form_matches_sampling, as for a constant
// environment: only where ns == ng).
#pragma once

#include <radiant/integrator.h>

#include "lights/environment_sh.h"

namespace radiant {

// The projection of the light when it is a textured environment whose
// samples reach every direction; null otherwise.
const EnvironmentSh* sh_control_variate(const Light& light);
// Whether the light has an SH control variate on this material (Lambert).
bool sh_control_variate_applies(const Light& light, const Bsdf& bsdf);
// U_G at the hit (W/(m^2 sr) per channel): rho / pi times the SH irradiance
// about the shading normal.
Vec3d sh_unshadowed_reflection(const EnvironmentSh& sh, const SurfaceHit& hit);

}  // namespace radiant
