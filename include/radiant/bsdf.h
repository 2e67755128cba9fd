// Reflectance models. All directions are in the local shading frame (normal
// +z), both pointing away from the surface: wo towards the viewer, wi towards
// the light. eval() returns the BRDF f(wo, wi) in sr^-1 WITHOUT the cosine
// factor; pdf() is per unit solid angle of wi.
#pragma once

#include <radiant/math.h>

#include <memory>
#include <optional>
#include <string>

namespace radiant {

struct BsdfSample {
  Rgb f;        // f(wo, wi), no cosine
  Vec3 wi;      // sampled direction (local frame)
  float pdf;    // solid-angle density of wi
};

class Bsdf {
 public:
  virtual ~Bsdf() = default;
  virtual Rgb eval(Vec3 wo, Vec3 wi) const = 0;
  // Importance-samples wi for the given wo from two uniform numbers and a
  // third one (u_lobe) for the choice between lobes. Returns nothing where
  // the sample falls below the horizon.
  virtual std::optional<BsdfSample> sample(Vec3 wo, float u_lobe, Vec2 u) const = 0;
  virtual float pdf(Vec3 wo, Vec3 wi) const = 0;
  // The diffuse reflectance (used by the ambient term, the albedo AOV and
  // the classic models' "diffuse" colour).
  virtual Rgb diffuse_albedo() const = 0;
  // Name for messages and headers ("lambert", "phong/normalized", ...).
  virtual std::string name() const = 0;

  // Splits eval into the diffuse and the specular part, for shading modes
  // that treat them differently (toon). Default: all diffuse.
  virtual Rgb eval_specular(Vec3 wo, Vec3 wi) const { return Rgb(0.0f); }
  // When f is one constant for every pair of directions above the surface
  // (wo.z > 0 and wi.z > 0) and 0 for the others, that constant, the very
  // value eval returns (Lambert: albedo / pi); nothing otherwise. A caller
  // that knows it needs only the cosines, not the shading frame.
  virtual std::optional<Rgb> constant_value() const { return std::nullopt; }

 protected:
  // The sample for a drawn direction wi, its value and density taken from
  // eval() and pdf() so that the three cannot drift apart. Nothing when wi
  // lies below the horizon or has no density.
  std::optional<BsdfSample> sample_for(Vec3 wo, Vec3 wi) const {
    if (wi.z <= 0.0f) return std::nullopt;
    const float density = pdf(wo, wi);
    if (!(density > 0.0f)) return std::nullopt;
    return BsdfSample{eval(wo, wi), wi, density};
  }
};

// Below the shading horizon on either side, every BRDF is zero (SPEC.md).
inline bool same_hemisphere_above(Vec3 wo, Vec3 wi) { return wo.z > 0.0f && wi.z > 0.0f; }

}  // namespace radiant
