// The delta lights (point, spot, directional) of a tile round as one batch:
// the receivers are the round's hits, each light is sampled for all of them
// with one Light::sample_li_batch call, and each receiver's f L cos is then
// formed as delta_light_radiance forms it (integrator.h), its shadow ray
// appended to a queue in the order of the receivers: one light and
// neighbouring pixels, coherent rays for 16-wide packets. A material with a
// constant value (Lambert, Bsdf::constant_value) needs no shading frame,
// only the two cosines against the shading normal.
#pragma once

#include "integrators/ray_queues.h"

#include <radiant/scene.h>

#include <optional>
#include <span>
#include <vector>

namespace radiant {

class DeltaLightBatch {
 public:
  // Room for `receivers` a round, so that no round allocates.
  void reserve(size_t receivers);
  void clear();
  // The hit (with a material) of the round's sample `sample`, seen from the
  // direction wo_world (towards the viewer).
  void add(const SurfaceHit& hit, Vec3 wo_world, uint32_t sample);
  // Every delta light of the scene, in scene order, for every receiver. To
  // sums[sample] it adds, light after light, what delta_lights_radiance
  // adds: the contribution when nothing is left to test (shadows off, or an
  // empty shadow segment), else Rgb(0) and the shadow ray with its
  // contribution goes to `deferred` (light by light, each light's rays in
  // the order the receivers were added).
  void shade(const Scene& scene, bool shadows, ShadowQueue& deferred, std::span<Rgb> sums);

 private:
  // What f cos needs at a receiver: wo in the shading frame (only wo.z,
  // dot(wo, ns), when the material is constant) and, for the other
  // materials, the material and the index of the receiver's frame.
  struct Receiver {
    Vec3 wo;
    uint32_t sample;
    const Bsdf* bsdf;  // null when constant
    Rgb constant;      // bsdf->constant_value()
    uint32_t frame;    // into m_frames, when bsdf is not null
  };
  // f at receiver j for light direction wi_world, and the cosine.
  Rgb reflectance(size_t j, Vec3 wi_world, float& cos_wi) const;

  std::vector<ShadingPoint> m_points;  // as Light::sample_li_batch takes them
  std::vector<Receiver> m_receivers;
  std::vector<Frame> m_frames;
  std::vector<LightSample> m_samples;
  // The last material's constant_value (neighbouring hits mostly share one).
  const Bsdf* m_last_bsdf = nullptr;
  std::optional<Rgb> m_last_constant;
};

}  // namespace radiant
