// Light sources. Delta lights (point, spot, directional) are evaluated
// exactly; extended lights (sphere, quad, mesh, environment) are sampled.
// Radiometry: radiance L in W/(m^2 sr), intensity I in W/sr, irradiance E in
// W/m^2 (SPEC.md). All positions and directions are in world space.
#pragma once

#include <radiant/math.h>

#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace radiant {

// The receiver: position and its front-facing normals (flipped towards the
// viewer), geometric ng and shading n.
struct ShadingPoint {
  Vec3 p{0.0f};
  Vec3 n{0, 0, 1};
  Vec3 ng{0, 0, 1};
};

// A light sample. li is the incident radiance (or, for a delta light, the
// irradiance-like term I / r^2 or E), NOT divided by pdf: MIS needs both.
// pdf is per unit solid angle (1 for delta lights). dist is the distance to
// the sampled point (infinity for directional and environment lights): a
// shadow ray towards wi up to dist decides visibility.
struct LightSample {
  Rgb li{0.0f};
  Vec3 wi{0.0f};
  float pdf = 0.0f;
  float dist = kInfinity;
  bool delta = false;
};

// Where a ray hit a light's surface: the point, the light's own (unflipped)
// geometric normal, the distance from the receiver and the light-local
// primitive index (triangle of a mesh light). For environments only the
// direction matters and dist is infinity.
struct LightHit {
  Vec3 p{0.0f};
  Vec3 n{0.0f};
  float dist = kInfinity;
  int prim = 0;
};

// The sample of `point` on an emitter's surface of (unflipped) normal n,
// drawn with density pdf_area per unit area (m^-2), as seen from sp: its
// solid-angle density is pdf_area dist^2 / cos_light. Nothing when the
// receiver sees the surface edge-on or from behind, or the density is not
// finite.
std::optional<LightSample> sample_from_area(const ShadingPoint& sp, Vec3 point, Vec3 n, Rgb li, float pdf_area);

// Which sampling technique a light uses: its best one (solid angle where the
// light allows it) or plain uniform area sampling (`--estimator light-area`).
enum class LightStrategy { Best, Area };

struct StandIn;

class Light {
 public:
  virtual ~Light() = default;
  virtual std::optional<LightSample> sample_li(const ShadingPoint& sp, Vec2 u, LightStrategy strategy) const = 0;
  // Several samples from one receiver: out[j] = sample_li(sp, u[j], strategy)
  // for every j (out.size() == u.size()), value for value. A light whose
  // sampling has a set-up per receiver (the quad's spherical rectangle)
  // overrides it to make that set-up once for all of them.
  virtual void sample_li_n(const ShadingPoint& sp, std::span<const Vec2> u, LightStrategy strategy,
                           std::span<std::optional<LightSample>> out) const;
  // sample_li for a batch of receivers with the same u (the tile
  // renderer's delta lights: one call per light for a round of hits):
  // out[i] is what sample_li(points[i], u, strategy) returns, or a sample
  // with li = 0 where it returns nothing. out is as long as points. The
  // default loops over sample_li; the delta lights override it with a loop
  // the compiler sees through (no virtual call per receiver).
  virtual void sample_li_batch(std::span<const ShadingPoint> points, Vec2 u, LightStrategy strategy,
                               std::span<LightSample> out) const;
  // Solid-angle density with which sample_li would have produced wi reaching
  // the point `hit` on the light; 0 for delta lights.
  virtual float pdf_li(const ShadingPoint& sp, Vec3 wi, const LightHit& hit, LightStrategy strategy) const = 0;
  // Radiance leaving the light at `hit` towards the receiver, along the
  // direction -wi (wi points from the receiver towards the light).
  virtual Rgb le(Vec3 wi, const LightHit& hit) const { return Rgb(0.0f); }
  virtual bool is_delta() const = 0;
  virtual bool is_environment() const { return false; }
  // True when the light's own surface can lie between a receiver and a point
  // sampled on it (a curved emitter seen near its silhouette). Point-like and
  // planar lights cannot: a segment meets a plane once.
  virtual bool can_occlude_own_samples() const { return false; }
  // Emitted power (luminance of W) for power-proportional light selection.
  virtual float power() const = 0;
  virtual std::string name() const = 0;
  // Called once the scene's bounding sphere is known (environments need it
  // for their power).
  virtual void set_scene_bounds(Vec3 center, float radius) {}
  // What the classic local models (docs/shading_modes.md) evaluate in place
  // of this light. Delta lights need none (empty); every extended light
  // gives point lights with its far-field intensity, or an ambient radiance.
  virtual StandIn stand_in() const;
};

// An extended light's stand-in for the classic modes: delta lights and a
// radiance (W/(m^2 sr)) added to the ambient term, with a description for
// the warning and the EXR header ("cosine point light at its centre").
struct StandIn {
  std::vector<std::unique_ptr<Light>> lights;
  Rgb ambient{0.0f};
  std::string description;
};

}  // namespace radiant
