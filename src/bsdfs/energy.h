// The energy rule shared by the two-lobe materials (docs/materials.md): a
// material whose diffuse albedo plus its specular colour times the largest
// directional albedo of its unit lobe exceeds 1 in some channel would reflect
// more than it receives. In a scene file that is a warning (the material is
// rendered as written), or an error under --strict-energy.
#pragma once

#include <radiant/math.h>

#include <string>

namespace radiant {

class ParamSet;
class SceneBuilder;

// The largest per-channel bound kd + ks * lobe_albedo.
inline float energy_bound(Rgb kd, Rgb ks, float lobe_albedo) { return max_component(kd + ks * lobe_albedo); }

// When the bound exceeds 1: throws InputError at params' "specular" if the
// builder is strict about energy, else records a warning naming the bound.
void check_energy(const ParamSet& params, Rgb kd, Rgb ks, float lobe_albedo, const std::string& model,
                  SceneBuilder& builder);

// Scales ks down (keeping kd) so that the bound holds; returns true and fills
// `message` with a warning when it had to.
bool clamp_energy(Rgb kd, Rgb& ks, float lobe_albedo, std::string& message);

}  // namespace radiant
