// The energy rule shared by the two-lobe materials (docs/materials.md): a
// material whose diffuse albedo plus its specular colour times the largest
// directional albedo of its unit lobe exceeds 1 in some channel would reflect
// more than it receives, and is an error in a scene file.
#pragma once

#include <radiant/math.h>

#include <string>

namespace radiant {

class ParamSet;

// The largest per-channel bound kd + ks * lobe_albedo.
inline float energy_bound(Rgb kd, Rgb ks, float lobe_albedo) { return max_component(kd + ks * lobe_albedo); }

// Throws InputError at params' "specular" when the bound exceeds 1.
void check_energy(const ParamSet& params, Rgb kd, Rgb ks, float lobe_albedo, const std::string& model);

// Scales ks down (keeping kd) so that the bound holds; returns true and fills
// `message` with a warning when it had to.
bool clamp_energy(Rgb kd, Rgb& ks, float lobe_albedo, std::string& message);

}  // namespace radiant
