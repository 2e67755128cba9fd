#include "bsdfs/energy.h"

#include <radiant/params.h>

#include <radiant/scene_builder.h>

#include <sstream>

namespace radiant {

namespace {
// Slack for float round-off in parameters written as decimals (0.7 + 0.3).
constexpr float kEnergySlack = 1e-5f;
}  // namespace

void check_energy(const ParamSet& params, Rgb kd, Rgb ks, float lobe_albedo, const std::string& model,
                  SceneBuilder& builder) {
  const float bound = energy_bound(kd, ks, lobe_albedo);
  if (bound <= 1.0f + kEnergySlack) return;
  std::ostringstream os;
  os << model << " reflects more than it receives: diffuse + specular * " << lobe_albedo
     << " (the lobe's largest albedo) reaches " << bound << " > 1";
  if (builder.strict_energy()) params.fail("specular", os.str() + "; lower diffuse or specular");
  builder.warn(params.file() + ": " + params.path_of("specular") + ": " + os.str() +
               "; rendered as written (--strict-energy refuses it)");
}

bool clamp_energy(Rgb kd, Rgb& ks, float lobe_albedo, std::string& message) {
  if (energy_bound(kd, ks, lobe_albedo) <= 1.0f + kEnergySlack) return false;
  const Rgb before = ks;
  for (int c = 0; c < 3; ++c) {
    const float room = std::max(0.0f, 1.0f - kd[c]);
    if (kd[c] + ks[c] * lobe_albedo > 1.0f) ks[c] = room / lobe_albedo;
  }
  std::ostringstream os;
  os << "specular [" << before.x << ", " << before.y << ", " << before.z << "] scaled to [" << ks.x << ", " << ks.y
     << ", " << ks.z << "] so that the material reflects at most what it receives";
  message = os.str();
  return true;
}

}  // namespace radiant
