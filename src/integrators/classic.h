// The classic local shading models of the local-illumination lecture
// (docs/shading_modes.md), evaluated with the exact delta lights
// (delta_lights_radiance) plus the ambient term albedo * c_a:
//   flat:    one evaluation per triangle, at its centroid, with its face
//            normal (Bouknight 1970): constant colour over each triangle;
//   gouraud: evaluations at the three vertices with the vertex normals,
//            blended with the hit's barycentrics (Gouraud 1971);
//   phong:   the normal interpolated barycentrically (SurfaceHit::ns) and
//            the model evaluated per pixel (Phong 1975);
//   toon:    non-photorealistic (Lake et al. 2000, "Stylized rendering
//            techniques for scalable real-time 3D animation"): n.l quantised
//            into bands, a hard specular highlight, dark silhouette edges.
// These models know only delta lights and the ambient term: an extended
// light lights surfaces through its stand-in (Light::stand_in(): point
// lights with its far-field intensity, or an environment's mean radiance in
// the ambient term) and is seen directly by camera rays as itself
// (emitted_radiance). True (untessellated) spheres have no triangles: flat
// and gouraud shade them per pixel, as phong does. All quantities are
// radiance in W/(m^2 sr); positions and directions are in world space.
#pragma once

#include <radiant/integrator.h>

#include <memory>
#include <span>
#include <string>
#include <vector>

namespace radiant {

// The toon mode's fixed look.
struct ToonStyle {
  int bands = 4;                // n.l in [0, 1] falls into `bands` equal bands, each
                                // shown at its midpoint (k + 1/2) / bands
  float edge_cos = 0.25f;       // |n.v| below this is a silhouette: black
  float highlight_ratio = 0.5f; // specular at or above this fraction of its peak:
                                // the peak (times the band), else nothing
};

class ClassicIntegrator final : public Integrator {
 public:
  // Builds the extended lights' stand-ins and resolves the ambient term once
  // (Scene::ambient; Auto: auto_ambient() over lights(); plus the
  // environments' stand-ins).
  ClassicIntegrator(const Scene& scene, const RenderOptions& options);
  // Deterministic: the sampler is not used (the camera's jitter still varies
  // the hit point inside a pixel, as for the reference).
  Rgb li(const Ray& ray, const std::optional<SurfaceHit>& hit, Sampler& sampler) const override;

  // The reflected radiance at a hit (no emission), by mode, for tests.
  Rgb shade(const Ray& ray, const SurfaceHit& hit) const;
  // The ambient radiance c_a this integrator adds (times the albedo).
  Rgb ambient() const { return m_ambient; }
  // The direction towards the camera from p (orthographic: -forward).
  Vec3 view_direction(Vec3 p) const;
  // The delta lights the local models evaluate: the scene's own and the
  // extended lights' stand-ins.
  std::span<const Light* const> lights() const { return m_lights; }

  // The local model at one point: lights() at p with shading normal n
  // and geometric normal ng (both on the viewer's side), seen from wo.
  Rgb local_model(Vec3 p, Vec3 n, Vec3 ng, Vec3 tangent, Vec3 wo, const Bsdf& bsdf) const;

 private:
  Rgb shade_flat(const Ray& ray, const SurfaceHit& hit) const;
  Rgb shade_gouraud(const Ray& ray, const SurfaceHit& hit) const;
  Rgb shade_phong(const Ray& ray, const SurfaceHit& hit) const;
  Rgb shade_toon(const Ray& ray, const SurfaceHit& hit) const;  // classic_toon.cpp

  const Scene& m_scene;
  RenderOptions m_options;
  std::vector<std::unique_ptr<Light>> m_stand_ins;
  std::vector<const Light*> m_lights;
  Rgb m_ambient{0.0f};
  ToonStyle m_toon;
};

// The toon mode's quantisation of cos(theta_i): 0 for c <= 0, else the
// midpoint of the band of [0, 1] that c falls into.
float toon_band(float cos_theta, int bands);

// "ambient": "auto": the area-weighted average over all surfaces of the
// diffuse part of the radiance the delta lights reflect,
//   c_a = sum_s int_{A_s} L_d(x) dA / sum_s A_s,
// where L_d(x) is the sum over both faces of the point (a sheet lit from one
// side counts once; the inside of a closed object lies in shadow). Points are
// deterministic and stratified over each surface's area (about
// `point_budget` in all, at least 64 per surface); shadow rays are always
// traced. `lights` are the delta lights that take part (the classic modes
// pass their lights(), stand-ins included); without it, the scene's delta
// lights. Emitters' own surfaces are skipped (they have no material).
Rgb auto_ambient(const Scene& scene, std::span<const Light* const> lights, int point_budget = 1 << 15);
Rgb auto_ambient(const Scene& scene, int point_budget = 1 << 15);

// "lights[k] quad -> point light at its centre, ...; ..." for every extended
// light of the scene (the stand-ins the classic modes use), or "".
std::string stand_in_summary(const Scene& scene);

}  // namespace radiant
