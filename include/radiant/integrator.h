// What runs at every camera sample: the Monte Carlo estimators of the
// reflectance equation, the analytic mode and the classic local shading
// models. The options mirror the command line (SPEC.md) and the scene's
// "render" block.
#pragma once

#include <radiant/light.h>
#include <radiant/sampler.h>
#include <radiant/scene.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace radiant {

class ParamSet;

// How extended lights are integrated (delta lights are always exact). Cv:
// closed-form control variates where a light has a closed form for the
// material at the hit, mis for the rest; Auto (the default): the same, except
// that a constant environment keeps its control variate for Lambert only
// (docs/estimators.md).
enum class Estimator { Uniform, Cosine, Bsdf, Light, LightArea, Mis, Analytic, Cv, Auto };
enum class ShadingMode { Reference, Flat, Gouraud, Phong, Toon };
enum class LightSelection { All, Uniform, Power };

// --replicates lies in [1, kMaxReplicates].
inline constexpr int kMaxReplicates = 64;

// The control-variate sample rule (RenderOptions::cv_samples).
enum class CvSamples : uint8_t { Fixed, Adaptive, Auto };

struct RenderOptions {
  int spp = 16;
  Estimator estimator = Estimator::Auto;
  SamplerType sampler = SamplerType::Sobol;
  int replicates = 8;      // randomised replicates per pixel (quasi-random samplers; sampler.h)
  uint64_t seed = 0;
  bool shadows = true;
  ShadingMode shading = ShadingMode::Reference;
  LightSelection light_selection = LightSelection::All;
  int light_samples = 1;   // per hit and selected light
  int bsdf_samples = 1;    // per hit
  // Control-variate samples per covered light (cv, auto): fixed
  // 2 x light_samples, adaptive per pixel sample from the pixel's earlier
  // samples in other replicates, or auto: adaptive where one light of the
  // scene can take the wide n, fixed otherwise (control_variates.h,
  // docs/estimators.md).
  CvSamples cv_samples = CvSamples::Auto;
  int threads = 0;         // 0: all cores
  bool quiet = false;
  float exposure = 0.0f;   // stops, for the PNG preview
  std::optional<std::pair<int, int>> resolution;
};

Estimator parse_estimator(const std::string& name);
ShadingMode parse_shading_mode(const std::string& name);
LightSelection parse_light_selection(const std::string& name);
// The names the three parse_* above accept, in order (for --help).
std::vector<std::string> estimator_names();
std::vector<std::string> shading_mode_names();
std::vector<std::string> light_selection_names();
// "fixed", "adaptive", "auto" (RenderOptions::cv_samples); throws
// InputError otherwise.
CvSamples parse_cv_samples(const std::string& name);
std::string to_string(CvSamples c);
std::string to_string(Estimator e);
std::string to_string(ShadingMode m);
std::string to_string(LightSelection s);

// Reads the scene's "render" block into options (flags applied afterwards
// override it).
void apply_render_block(const ParamSet& render, RenderOptions& options);

// Extra per-sample outputs, for AOVs.
struct SampleAovs {
  Rgb albedo{0.0f};
  Vec3 normal{0.0f};
  float depth = 0.0f;
};

// The tile renderer's queue of shadow rays (src/integrators/ray_queues.h):
// the estimators append the rays that need nothing but an occlusion test,
// and the tile renderer traces a round's worth together as packets.
struct ShadowQueue;

class Integrator {
 public:
  virtual ~Integrator() = default;
  // Radiance arriving at the camera along `ray`, whose closest hit is `hit`
  // (nullopt: it escaped). The sampler is positioned after the camera's own
  // dimensions.
  virtual Rgb li(const Ray& ray, const std::optional<SurfaceHit>& hit, Sampler& sampler) const = 0;
};

// The integrator the options ask for (throws InputError when the scene has
// something the chosen mode cannot handle, e.g. an analytic render of a light
// without a closed form).
std::unique_ptr<Integrator> make_integrator(const Scene& scene, const RenderOptions& options);

// The shadow test of a light sample at sp + dist wi carrying `contribution`:
// true when the caller should add the contribution now (the segment is
// clear). With `deferred` the ray goes there with its contribution and the
// answer is false (the tile renderer adds it if the ray is not blocked).
// (wi and contribution by reference: passed in registers and spilled, g++
// reloads them across the spills and stalls on store forwarding.)
bool visible_now(const Scene& scene, const ShadingPoint& sp, const Vec3& wi, float dist, const Rgb& contribution,
                 ShadowQueue* deferred);

// Whether the light sample ls of light index `light` reaches sp: the shadow
// ray, plus the light's own surface where it can stand in its way.
bool light_sample_visible(const Scene& scene, const ShadingPoint& sp, const LightSample& ls, int light);

// What each light of the scene is integrated with under these options, for
// the EXR header ("light_estimators"): "lights[0] quad: cv, else mis; ...".
std::string light_estimators(const Scene& scene, const RenderOptions& options);

// Exact direct light from every delta light at sp, seen from wo (world), with
// shadow rays when `shadows`: sum_k f(wo, wi_k) li_k cos(theta_k).
// `frame` is the shading frame at sp. With `deferred`, the shadow rays and
// their contributions go there instead of being traced.
Rgb delta_lights_radiance(const Scene& scene, const ShadingPoint& sp, const Frame& frame, Vec3 wo_world,
                          const Bsdf& bsdf, bool shadows, ShadowQueue* deferred = nullptr);
// One delta light's term of that sum (a scene light or a classic stand-in),
// wo in the local frame.
Rgb delta_light_radiance(const Scene& scene, const Light& light, const ShadingPoint& sp, const Frame& frame, Vec3 wo,
                         const Bsdf& bsdf, bool shadows, ShadowQueue* deferred = nullptr);

// Radiance of the lights a ray sees directly: the emitter it hit, or every
// environment when it escaped.
Rgb emitted_radiance(const Scene& scene, const Ray& ray, const std::optional<SurfaceHit>& hit);
Rgb emitted_radiance(const Scene& scene, const Ray& ray, const SurfaceHit* hit);  // null: escaped

}  // namespace radiant
