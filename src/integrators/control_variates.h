// Closed-form control variates for the extended lights (`--estimator cv` and
// the per-light choice of `--estimator auto`). For a light whose unshadowed
// integral U at the hit has a closed form (analytic.h), n light samples
// (control_variate_samples below) give unshadowed values F_j = f L cos / pdf and visibilities
// V_j, and the shadowed integral is estimated by
//   X = (1/n) sum_j [ beta_j U + (F_j V_j - beta_j F_j) ],
//   beta_j = mean of V_i over the other valid samples i != j (1 if none).
// Each beta_j is a function of the other samples' sampler dimensions only,
// independent of sample j's (one sampler point, separate dimensions), so
// E[beta_j (U - F_j)] = E[beta_j] E[U - F_j] = 0 and X is unbiased
// (docs/estimators.md). X is linear in the visibilities, so its shadow rays
// can be deferred like any other, each carrying its own coefficient.
#pragma once

#include <radiant/integrator.h>
#include <radiant/sampling.h>

#include "integrators/analytic.h"

#include <utility>
#include <vector>

namespace radiant {

class EnvironmentLight;

// n, the light samples per covered light and camera sample, under cv and
// auto alike: 2 x light_samples; 0 turns the control variates off. Measured
// (docs/estimators.md, "How many samples per hit"): a larger n under auto
// (4 or 8 x) paid only where penumbra visibility is most of the error
// (quad_occlusion, 2.2x and 3.0x mis against 1.2x) and lost elsewhere (the
// default scene 1.34x and 1.05x against 1.45x, mixed_lights 0.61x and 0.41x
// against 0.76x), so n stays. A function of the options alone, so a resumed
// render re-derives it from the checkpoint's header.
inline constexpr int kSamplesPerLightSample = 2;
int control_variate_samples(const RenderOptions& options);

// Adaptive n (--cv-samples adaptive, docs/estimators.md): a pixel sample
// takes the wide n = kWideFactor x control_variate_samples() (measured: 8
// paid more than 4 on quad_occlusion, the same on the default scene) where the
// pixel's earlier samples in other replicates (any earlier sample with the
// independent sampler) saw penumbra, the narrow n elsewhere (Film::cv_wide,
// decided before the sample is drawn). Every sample reserves the wide n's
// sampler dimensions. A sample sees penumbra when its first two draws of some
// covered light disagree in visibility; those two draws use the same
// dimensions and the same light samples whatever n is, so what a sample
// reports does not depend on its own n. On only with cv or auto, shadows, at
// least one light sample, and a sampler with independent earlier samples
// (independent, or R > 1 replicates); under CvSamples::Auto (the default)
// only where exactly one light of the scene can take the wide n
// (wide_cv_lights). Measured (docs/estimators.md, 256 spp): with one such
// light the wide n paid (quad_occlusion 4.1x mis against 1.4x for fixed n,
// the default scene 1.7x against 1.5x), with two (mixed_lights) it lost
// (0.44x against 0.76x).
inline constexpr int kWideFactor = 8;
bool adaptive_cv_samples(const Scene& scene, const RenderOptions& options);
// The lights that can take the wide n: extended, not environments, with a
// control variate on some material of the scene.
int wide_cv_lights(const Scene& scene, Estimator estimator);
// The wide n (the narrow one when the rule is off).
int control_variate_samples_wide(const Scene& scene, const RenderOptions& options);

// The largest Phong exponent auto gives a control variate. Past order 128
// the polygon moments (Arvo 1995) take a lobe that meets no edge whole, but
// a lobe that straddles an edge still costs time in proportion to the
// exponent. Measured (docs/estimators.md, 64x64, 64 spp, cv over mis in
// efficiency): quad_occlusion with a normalized Phong floor 4.3x at 128,
// 4.7x at 1024, 2.0x at 4096, 1.2x at 8192, 0.34x at 30000; the hostile
// floor under a light covering the lobe 6.1x at 1024, 1.4x at 1e5.
inline constexpr int kAutoMaxPhongExponent = 4096;

class ControlVariates {
 public:
  ControlVariates(const Scene& scene, const RenderOptions& options);

  // Whether light k gets a control variate on this material wherever the
  // closed form matches the estimators' domain (cv: it has a closed form;
  // auto: also not an environment on a glossy material, where light
  // sampling is a poor match for the lobe; and not a Phong lobe sharper
  // than kAutoMaxPhongExponent).
  static bool applies(const Light& light, const Bsdf& bsdf, Estimator estimator);
  // Whether it applies on some material of the scene.
  static bool applies_somewhere(const Scene& scene, const Light& light, Estimator estimator);

  // Whether light k (an index into scene.lights) is estimated here at this
  // hit; every other light is left to mis.
  bool covers(int k, const SurfaceHit& hit) const;
  // The sum of X over the lights covered at the hit. `frame` is the shading
  // frame, wo the view direction in it, wo_world the same in world space.
  Rgb estimate(const SurfaceHit& hit, const Frame& frame, Vec3 wo, Vec3 wo_world, Sampler& sampler,
               ShadowQueue* deferred) const;

 private:
  // covers() and X for the material's row (row_of(hit.bsdf)), which
  // estimate() looks up once per hit for all the lights.
  bool covers_in_row(size_t row, int k, const SurfaceHit& hit) const;
  Rgb light_estimate(size_t row, int k, const SurfaceHit& hit, const Frame& frame, Vec3 wo, Vec3 wo_world,
                     Sampler& sampler, ShadowQueue* deferred) const;
  // Light sample ls's shadow test, carrying c: true when c counts now (else
  // it went to `deferred`). A nonzero probe_bit records the draw as one of
  // the sample's two penumbra probes for the light (ShadowQueue::partial).
  bool shadow_test(int k, const ShadingPoint& sp, const LightSample& ls, Rgb c, ShadowQueue* deferred,
                   uint32_t probe_bit) const;

  const Scene& m_scene;
  bool m_shadows;
  int m_samples;       // n, per covered light and camera sample
  int m_samples_wide;  // n where the pixel asks for more (adaptive n), else m_samples
  // Per (material, light): whether the pair has a control variate (under
  // auto: one that pays, docs/estimators.md); the row of a BSDF by its
  // address, sorted (a few entries: cheaper per hit than a hash lookup).
  std::vector<std::pair<const Bsdf*, size_t>> m_row;
  // hit_bsdf's row, or kNoRow for a BSDF not in the scene.
  static constexpr size_t kNoRow = static_cast<size_t>(-1);
  size_t row_of(const Bsdf* hit_bsdf) const;
  std::vector<char> m_table;
  std::vector<ClosedForm> m_forms;  // per (material, light), the same rows: U without a type test per hit
  std::vector<char> m_check_hemisphere;  // per light: closed_form_matches_sampling needed where ns != ng
  std::vector<const EnvironmentLight*> m_sh;  // per light: its SH control (sh_control_variate.h) or null
};

}  // namespace radiant
