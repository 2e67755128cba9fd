// The analytic estimator (`--estimator analytic`): the reflected radiance in
// closed form wherever one exists, so that a reference image needs no
// samples at all. UNSHADOWED BY DEFINITION: no visibility is evaluated (the
// EXR header says so: "analytic": "unshadowed closed form"); compare it with
// Monte Carlo renders made with --no-shadows, or on scenes without occluders.
//
// What it covers (anything else is an InputError naming the light or the
// material):
//   point, spot, directional   any material (delta_lights_radiance, no shadow rays)
//   sphere light               Lambert (Snyder 1996: horizon-clipped)
//   quad, triangle/mesh light  Lambert (Lambert 1760 / Arvo 1994, the polygon
//                              clipped to the tangent plane);
//                              Phong, integer exponent up to kMaxExponent (Arvo 1995 axial and
//                              double-axis moments, the polygon clipped to
//                              both the tangent plane and the lobe's half-space)
//   constant environment       Lambert (rho L); Phong, integer exponent
//                              (directional albedo over the lune n.u > 0, r.u > 0)
// The receiver's hemisphere is that of the shading normal.
//
// The closed forms themselves are plain functions of geometry (below), in
// double precision, radiance-free: multiply by L.
#pragma once

#include <radiant/integrator.h>

#include <glm/vec3.hpp>

#include <array>
#include <initializer_list>
#include <span>

namespace radiant {

class Phong;

namespace analytic {

using Vec3d = glm::dvec3;

// The largest Phong exponent with a closed form here: the moments'
// recurrence takes that many steps where a lobe straddles an edge (about 10
// ms a hit at 2^20), and an exponent the recurrence counts must fit an int.
// Sharper lobes are mirrors for any purpose a renderer has; they go to mis.
inline constexpr int kMaxExponent = 1 << 20;

// Irradiance per unit radiance, E / L (sr, cosine-weighted), at a receiver
// with unit normal n from a uniform sphere of radius R whose centre is at
// distance d (R < d) and at angle theta from n: sin(s) = R / d. Snyder 1996's
// formula where the sphere straddles the horizon.
double sphere_irradiance(double sin_s, double cos_theta);

// A convex polygon, vertices relative to the receiver and in order, held on
// the stack so that a closed form allocates nothing: radiant's emitters are
// triangles and quads, and each clip against a plane adds at most one vertex
// to a convex polygon (a quad clipped by three planes has at most 7).
struct Polygon {
  static constexpr size_t kCapacity = 16;
  std::array<Vec3d, kCapacity> v;
  size_t n = 0;
  Polygon() = default;
  Polygon(std::initializer_list<Vec3d> vertices);
  std::span<const Vec3d> vertices() const { return {v.data(), n}; }
  operator std::span<const Vec3d>() const { return vertices(); }
  void push(Vec3d p) { v[n++] = p; }
};

// Keeps the part of the polygon with dot(plane_normal, p) >= 0
// (Sutherland-Hodgman against a plane through the receiver); the polygon
// itself when no vertex is below the plane. At most kCapacity - 1 vertices
// (std::length_error otherwise).
Polygon clip_polygon(std::span<const Vec3d> polygon, Vec3d plane_normal);

// Axial moment tau^m(w) = integral over the polygon's solid angle of
// (w . u)^m du (sr), for a polygon (relative vertices) that lies where
// w . u >= 0 (clip first). tau^0 is the solid angle; tau^1(n) = E / L
// (Lambert's formula). Arvo 1995, with the edge integrals' recurrence.
double axial_moment(std::span<const Vec3d> polygon, Vec3d w, int m);

// Double-axis moment integral of (w . u)^m (v . u) du over the polygon (w, v
// unit), for the cosine-weighted Phong lobe; the polygon must lie where both
// w . u >= 0 and v . u >= 0. Arvo 1995.
double double_axis_moment(std::span<const Vec3d> polygon, Vec3d w, Vec3d v, int m);

// E / L of a polygonal emitter (Lambert's formula after clipping to the
// tangent plane of n): the irradiance a unit-radiance polygon gives.
double polygon_irradiance(std::span<const Vec3d> polygon, Vec3d n);
// The same for a polygon that lies where n . u >= 0 already (no clipping).
double clipped_polygon_irradiance(std::span<const Vec3d> polygon, Vec3d n);

// The integral of (r . u)^m over the lune {n . u > 0, r . u > 0} where r is
// the mirror direction at view angle theta (M_m in CLOSED_FORMS.md), and the
// normalized Phong directional albedo a_p built from it.
double lune_moment(double cos_theta, int m);
double normalized_phong_albedo(double cos_theta, int p);

}  // namespace analytic

// The per-light closed forms behind both the analytic estimator and the
// control variates (control_variates.cpp).
//
// Whether the (extended) light has a closed form for the material: the table
// above; false for delta lights.
bool has_closed_form(const Light& light, const Bsdf& bsdf);
// Whether, at this hit, the closed form integrates exactly the domain the
// Monte Carlo estimators do (directions above both the shading and the
// geometric tangent plane): always for polygons (clipped to both), for a
// sphere light when it lies wholly above the geometric plane too, for an
// environment only where ns == ng (normals equal to round-off, 1e-9 in
// cos, count as equal).
bool closed_form_matches_sampling(const Light& light, const SurfaceHit& hit);
// The unshadowed reflected radiance towards wo_world (world, unit) from one
// light with has_closed_form(light, *hit.bsdf): integral over the light of
// f(wo, wi) L(wi) cos(theta_i) dwi with no visibility (W/(m^2 sr)).
Rgb unshadowed_reflection(const Light& light, const SurfaceHit& hit, Vec3 wo_world);

// One light's closed form for one material, its concrete types recognised
// once (at construction) rather than at every hit: what a renderer that
// evaluates the pair at many hits keeps (the control variates' table).
class ClosedForm {
 public:
  ClosedForm(const Light& light, const Bsdf& bsdf);
  // has_closed_form(light, bsdf).
  bool exists() const { return m_kind != Kind::None; }
  // unshadowed_reflection(light, hit, wo_world) for a hit whose material is
  // this pair's (0 where none exists).
  Rgb unshadowed(const SurfaceHit& hit, Vec3 wo_world) const;

 private:
  enum class Kind { None, Sphere, Quad, Mesh, ConstantEnvironment };
  Kind m_kind = Kind::None;
  const Light* m_light;
  const Bsdf* m_bsdf;
  const Phong* m_phong = nullptr;  // the material when it is Phong, null for Lambert
};

class AnalyticIntegrator final : public Integrator {
 public:
  // Checks every light against every material the surfaces use and throws
  // InputError naming the first pair without a closed form.
  AnalyticIntegrator(const Scene& scene, const RenderOptions& options);
  Rgb li(const Ray& ray, const std::optional<SurfaceHit>& hit, Sampler& sampler) const override;

  // The reflected radiance at a hit towards wo_world (no emission).
  Rgb reflected(const SurfaceHit& hit, Vec3 wo_world) const;

 private:
  const Scene& m_scene;
};

}  // namespace radiant
