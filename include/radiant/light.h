// Light sources. Delta lights (point, spot, directional) are evaluated
// exactly; extended lights (sphere, quad, mesh, environment) are sampled.
// Radiometry: radiance L in W/(m^2 sr), intensity I in W/sr, irradiance E in
// W/m^2 (SPEC.md). All positions and directions are in world space.
#pragma once

#include <radiant/math.h>

#include <cstddef>
#include <cstdint>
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

// The receivers of a batch read where they lie (the tile renderer's hit
// records, in place): receiver k is the record index[k] of an array of
// records `stride` bytes apart, each with its position at offset 0 and its
// shading and geometric normals at n_offset and ng_offset (a ShadingPoint's
// p, n, ng). of() views an array of ShadingPoints.
struct ReceiverPoints {
  const std::byte* base = nullptr;
  size_t stride = sizeof(ShadingPoint);
  size_t n_offset = offsetof(ShadingPoint, n);
  size_t ng_offset = offsetof(ShadingPoint, ng);
  std::span<const uint32_t> index;

  static ReceiverPoints of(std::span<const ShadingPoint> points, std::span<const uint32_t> index) {
    return {reinterpret_cast<const std::byte*>(points.data()), sizeof(ShadingPoint), offsetof(ShadingPoint, n),
            offsetof(ShadingPoint, ng), index};
  }
  size_t size() const { return index.size(); }
  // Receiver k's position, or one of its normals, as three floats.
  Vec3 p(size_t k) const { return at(k, 0); }
  ShadingPoint point(size_t k) const { return {at(k, 0), at(k, n_offset), at(k, ng_offset)}; }

 private:
  Vec3 at(size_t k, size_t offset) const {
    return load_vec3(*reinterpret_cast<const Vec3*>(base + size_t(index[k]) * stride + offset));
  }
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
  // renderer's delta lights: one call per light for a round of hits, read
  // in place): out[k] is what sample_li(points.point(k), u, strategy)
  // returns, or a sample with li = 0 where it returns nothing. out is as
  // long as points. The default loops over sample_li; the delta lights
  // override it with a loop the compiler sees through (no virtual call per
  // receiver), reading only the positions.
  virtual void sample_li_batch(const ReceiverPoints& points, Vec2 u, LightStrategy strategy,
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
