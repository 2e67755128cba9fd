// An environment map's radiance projected onto the real spherical harmonics
// of order <= 2 (9 coefficients per RGB channel), and the exact irradiance of
// that projection: Ramamoorthi and Hanrahan 2001, "An Efficient
// Representation for Irradiance Environment Maps". The control variate for
// diffuse receivers under a textured environment (docs/estimators.md) uses
// G(w) = radiance(w) as its stand-in for the map and irradiance(n) as G's
// exactly known integral against the clamped cosine.
//
// Directions are world-space unit vectors (x, y, z); the basis is the usual
// real one written in those Cartesian coordinates (any orthonormal frame
// gives an orthonormal basis, and the clamped-cosine convolution is
// rotation-invariant, so the map's +y "up" needs no special frame):
//   Y_0  = 1 / (2 sqrt(pi))
//   Y_1.. = sqrt(3 / (4 pi)) (y, z, x)
//   Y_4.. = sqrt(15 / (4 pi)) (xy, yz), sqrt(5 / (16 pi)) (3 z^2 - 1),
//           sqrt(15 / (4 pi)) xz, sqrt(15 / (16 pi)) (x^2 - y^2)
#pragma once

#include <radiant/math.h>

#include <array>
#include <numbers>
#include <span>
#include <vector>

namespace radiant {

class EnvironmentSh {
 public:
  static constexpr int kCount = 9;  // (order + 1)^2 for order 2
  using Coefficients = std::array<Vec3d, kCount>;  // per channel (R, G, B)

  EnvironmentSh() = default;
  explicit EnvironmentSh(const Coefficients& c) : m_c(c) {}

  // The exact L2 projection of a piecewise-constant latitude-longitude map
  // (width x height texels, row 0 at +y, SPEC.md's mapping as in
  // environment.h): each texel's integral of every basis function over its
  // cell is evaluated in closed form, so a constant map projects to exactly
  // that constant (up to round-off).
  static EnvironmentSh project(int width, int height, std::span<const Rgb> texels);

  // The 9 basis functions at the unit direction w.
  static std::array<double, kCount> basis(Vec3d w);
  // The clamped-cosine convolution coefficients per band (R&H 2001, eq. 8):
  // int Y_lm(u) max(0, n . u) du = kBand[l] Y_lm(n): pi, 2 pi / 3, pi / 4.
  static constexpr std::array<double, 3> kBand = {std::numbers::pi, 2.0 * std::numbers::pi / 3.0,
                                                    std::numbers::pi / 4.0};

  const Coefficients& coefficients() const { return m_c; }
  // G(w) = sum_i c_i Y_i(w) (W/(m^2 sr) per channel; may be negative).
  Vec3d radiance(Vec3d w) const;
  // int G(u) max(0, n . u) du over the sphere (the hemisphere above the unit
  // normal n; W/m^2 per channel), in closed form.
  Vec3d irradiance(Vec3d n) const;

 private:
  Coefficients m_c{};
};

// The control variate's stand-in for a map, G = G_rest + G_bright: a map's
// brightest texels (a sun) are what an order-2 projection represents worst,
// and under luminance importance sampling they are also where G / pdf would
// matter least, while the projection smears their power over the sky where
// the density is low (a heavy tail). So the bright texels (luminance at
// least `bright_ratio` times the map's mean) are taken out, grouped into
// clusters of texels within `cluster_angle` radians of the cluster's first
// (brightest) texel, and stand for themselves: for a receiver of normal n,
//   G(w) = rest(w) + sum_c [w in a texel of cluster c, c wholly above n's
//          horizon] L(w)
// with rest the SH projection of the map without them. Each part's
// clamped-cosine integral is exact: rest's closed form, and n . M_c for a
// cluster wholly above the horizon, M_c = sum over its texels of
// L int_cell w dw (the cell's first moment, in closed form). A cluster that
// reaches below the horizon stands for itself nowhere (rest alone); "wholly
// above" is decided by a cone around the cluster's axis that contains all
// its cells. The parts are separate so that each can have its own beta.
class EnvironmentControl {
 public:
  EnvironmentControl() = default;
  EnvironmentControl(int width, int height, std::span<const Rgb> texels, float bright_ratio, double cluster_angle,
                     int max_clusters);

  // The rest's projection (rest.radiance(w), rest.irradiance(n)).
  const EnvironmentSh& rest() const { return m_rest; }
  // The cluster of the texel (row-major index) when it is wholly above the
  // horizon of the unit normal n, else -1.
  int cluster_above(size_t texel, Vec3d n) const;
  size_t cluster_count() const { return m_clusters.size(); }
  // Whether cluster c is wholly above n's horizon, its axis (a unit
  // direction), and n . M_c (W/m^2 per channel; meaningful when above).
  bool above(size_t c, Vec3d n) const { return glm::dot(n, m_clusters[c].axis) > m_clusters[c].sin_radius; }
  Vec3d axis(size_t c) const { return m_clusters[c].axis; }
  Vec3d irradiance(size_t c, Vec3d n) const;
  size_t bright_texels() const { return m_bright; }

 private:
  struct Cluster {
    Vec3d axis{0.0};
    double sin_radius = 0.0;  // above n's horizon when n . axis > sin_radius
    std::array<Vec3d, 3> moment{};  // per channel: sum of L_c int_cell w dw
  };

  EnvironmentSh m_rest;
  std::vector<Cluster> m_clusters;
  std::vector<int> m_cluster_of;  // per texel: its cluster, -1 if none
  size_t m_bright = 0;
};

}  // namespace radiant
