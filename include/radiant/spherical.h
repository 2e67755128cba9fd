// Solid-angle warps onto planar emitters: the square [0,1)^2 mapped onto the
// spherical rectangle and the spherical triangle a planar rectangle or
// triangle subtends from a viewpoint. Both are uniform in solid angle, so
// their density is 1 / solid_angle (sr^-1). Positions are in world space
// (metres); the internal arithmetic is double precision so that small
// solid angles keep their accuracy. Each warp has its inverse (point on the
// emitter -> square), which the round-trip tests use.
#pragma once

#include <radiant/math.h>

#include <span>

namespace radiant {

// Solid angle below which the spherical warps are replaced by area sampling
// (their solid angle, a difference of angle sums, loses its relative
// accuracy), and above which the triangle warp is (a triangle close to a
// hemisphere, seen from nearly its own plane, makes Arvo's formulas
// ill-conditioned).
inline constexpr double kMinSphericalSolidAngle = 1e-6;
inline constexpr double kMaxSphericalTriangleSolidAngle = 6.2;

// The spherical rectangle seen from `origin` of the planar rectangle
// corner + s ex + t ey, s,t in [0,1], ex and ey orthogonal (Urena, Fajardo
// and King 2013, "An Area-Preserving Parametrization for Spherical
// Rectangles"). The rectangle may face either way; it must not contain the
// origin in its plane (then solid_angle() is 0 and nothing can be sampled).
class SphericalRectangle {
 public:
  SphericalRectangle(Vec3 origin, Vec3 corner, Vec3 ex, Vec3 ey);

  double solid_angle() const { return m_solid_angle; }
  bool valid() const { return m_solid_angle > 0.0; }
  // The point of the rectangle (world space) that u maps to; its direction
  // from the origin is uniformly distributed over the spherical rectangle.
  Vec3 sample(Vec2 u) const;
  // The inverse: the square point that maps to the rectangle point p.
  Vec2 invert(Vec3 p) const;

 private:
  Vec3d m_origin, m_x, m_y, m_z;  // local frame: x along ex, y along ey, z0 < 0
  double m_x0 = 0, m_x1 = 0, m_y0 = 0, m_y1 = 0, m_z0 = 0;
  double m_b0 = 0, m_b1 = 0, m_k = 0, m_solid_angle = 0;
};

// What a spherical rectangle needs of its planar rectangle corner + s ex + t
// ey (s, t in [0, 1], ex and ey orthogonal) whatever the viewpoint: the
// orthonormal frame (x along ex, y along ey, z = x cross y) and the extents
// (metres), computed once per light.
struct RectangleFrame {
  RectangleFrame() = default;
  RectangleFrame(Vec3 corner, Vec3 ex, Vec3 ey);

  Vec3d corner_d, x_d, y_d, z_d;  // double: the viewpoint's projection
  Vec3 corner, x, y;              // float: rebuilding sampled points
  float width = 0, height = 0;    // |ex|, |ey|
};

// Below this solid angle (sr) SphericalRectangleF samples in double: in float
// the sampled x loses ~1e-7 / Omega of the rectangle's width (the angle
// u Omega is added to one of order 1), see docs/lights.md.
inline constexpr float kMinFloatRectangleSolidAngle = 1e-3f;
// Above this bound on a float sample's rounding error (a fraction of the
// rectangle's extents; a first-order bound computed with the sample: the
// viewpoint nearly in a huge light's plane, near an edge or a corner)
// SphericalRectangleF samples in double.
inline constexpr float kFloatSampleTolerance = 1e-4f;

// The spherical rectangle of `frame` seen from `origin`, mostly in float:
// the same map as SphericalRectangle (Urena, Fajardo and King 2013), with the
// interior-angle sums replaced by exact identities free of inverse
// trigonometry and cancellation (docs/lights.md, "Spherical rectangle in
// float"): the solid angle by Van Oosterom and Strackee's formula on the two
// triangles (the triple products are exact: h |ex| |ey|), the angle k of the
// x edge by its cosine and sine as products of the edge-plane normals, the
// sampled angle k + u Omega by angle addition. The viewpoint is projected
// onto the frame in double (its height above a light nearly edge-on keeps
// its relative accuracy); below kMinFloatRectangleSolidAngle, or where the
// float sample's error bound exceeds kFloatSampleTolerance, the sample is
// made in double from there. It keeps a pointer to the frame, which must
// outlive it.
class SphericalRectangleF {
 public:
  SphericalRectangleF(const RectangleFrame& frame, Vec3 origin);

  // Solid angle (sr); 0 when the origin is in the rectangle's plane.
  float solid_angle() const { return m_solid_angle; }
  bool valid() const { return m_solid_angle > 0.0f; }
  // Whether sample() works in double (the solid angle is below
  // kMinFloatRectangleSolidAngle).
  bool samples_in_double() const { return m_solid_angle < kMinFloatRectangleSolidAngle; }
  // The point of the rectangle (world space) that u maps to, uniformly
  // distributed in solid angle; valid() must hold. *in_double (if given)
  // says whether it was made in double: below the solid-angle threshold, or
  // where the float map's error bound exceeds kFloatSampleTolerance.
  Vec3 sample(Vec2 u, bool* in_double = nullptr) const;
  // out[j] = sample(u[j]) for every j, point for point, with the map's set-up
  // (the interior angles and edge planes, in float or in double) made once.
  void sample_n(std::span<const Vec2> u, std::span<Vec3> out) const;

 private:
  Vec3 sample_double(Vec2 u) const;
  // The rectangle's point at offsets dx, dy (clamped) from the corner.
  Vec3 on_rectangle(float dx, float dy) const;

  const RectangleFrame* m_frame;
  double m_x0d = 0, m_y0d = 0, m_hd = 0;  // the origin's offsets, double
  // The same and the extents in float, in units of m_unit (metres): the
  // largest of them, so that the float map neither overflows nor underflows.
  float m_x0 = 0, m_y0 = 0, m_h = 0, m_w = 0, m_l = 0, m_unit = 1;
  float m_solid_angle = 0;
};

// SphericalRectangleF(frame, origin).solid_angle() without the sampling
// set-up (the pdf of a direction: 1 / solid angle).
float rectangle_solid_angle(const RectangleFrame& frame, Vec3 origin);

// The spherical triangle with vertices at the unit directions a, b, c (Arvo
// 1995, "Stratified Sampling of Spherical Triangles"). Its solid angle comes
// from Van Oosterom and Strackee's formula (1983), accurate for small
// triangles.
class SphericalTriangle {
 public:
  SphericalTriangle(Vec3 a, Vec3 b, Vec3 c);
  // The spherical triangle the planar triangle p0 p1 p2 subtends from origin.
  static SphericalTriangle from_points(Vec3 origin, Vec3 p0, Vec3 p1, Vec3 p2);

  double solid_angle() const { return m_solid_angle; }
  // A unit direction, uniform in solid angle over the triangle.
  Vec3 sample(Vec2 u) const;
  // The inverse: the square point that maps to the unit direction w inside
  // the triangle.
  Vec2 invert(Vec3 w) const;

 private:
  SphericalTriangle(const Vec3d& a, const Vec3d& b, const Vec3d& c);

  Vec3d m_a, m_b, m_c;
  double m_alpha = 0;        // interior angle at a
  double m_solid_angle = 0;  // spherical excess
};

// The solid angle of the planar triangle p0 p1 p2 seen from origin (Van
// Oosterom and Strackee 1983), in double precision.
double triangle_solid_angle(Vec3 origin, Vec3 p0, Vec3 p1, Vec3 p2);

}  // namespace radiant
