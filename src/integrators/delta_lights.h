// The delta lights (point, spot, directional) of a tile round as one batch:
// the receivers are the round's camera hits with a material, read where
// they lie (the tile renderer's hit records, by index: nothing is copied
// per hit), each light is sampled for all of them with one
// Light::sample_li_batch call, and each receiver's f L cos is then formed
// as delta_light_radiance forms it (integrator.h), its shadow ray written
// straight into 16-wide packets in the order of the receivers: one light
// and neighbouring pixels, coherent rays. A material with a constant value
// (Lambert, Bsdf::constant_value) needs no shading frame, only the two
// cosines against the shading normal.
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
  // Every delta light of the scene, in scene order, for every hit of the
  // round with a material: hits[i] (where found[i]) of camera ray rays[i],
  // seen from -rays[i].d. To sums[i] it adds, light after light, what
  // delta_lights_radiance adds: the contribution when nothing is left to
  // test (shadows off, or an empty shadow segment), else Rgb(0) and the
  // shadow ray with its contribution goes to `deferred` (light by light,
  // each light's rays in the order of the samples).
  void shade(const Scene& scene, std::span<const Ray> rays, std::span<const SurfaceHit> hits,
             std::span<const uint8_t> found, bool shadows, ShadowPackets& deferred, std::span<Rgb> sums);

 private:
  // The receivers (samples i with a material) and, for each, the index of
  // its shading frame in m_frames, or kConstant.
  void gather(std::span<const Ray> rays, std::span<const SurfaceHit> hits, std::span<const uint8_t> found);
  // The constant value of `bsdf` (neighbouring hits mostly share one).
  const std::optional<Rgb>& constant_of(const Bsdf* bsdf) {
    if (bsdf != m_last_bsdf) {
      m_last_bsdf = bsdf;
      m_last_constant = bsdf->constant_value();
    }
    return m_last_constant;
  }
  static constexpr uint32_t kConstant = ~0u;
  // A receiver of a material that is not constant: its frame, and wo in it.
  struct Framed {
    Frame frame;
    Vec3 wo;
  };

  std::vector<uint32_t> m_receivers;  // sample numbers, as sample_li_batch reads them
  std::vector<uint32_t> m_frame_of;   // per receiver: into m_frames, or kConstant
  std::vector<Framed> m_frames;
  std::vector<LightSample> m_samples;
  const Bsdf* m_last_bsdf = nullptr;
  std::optional<Rgb> m_last_constant;
};

}  // namespace radiant
