// Warps from the unit square to directions and points, each with its density
// and, where it exists, its inverse. Densities of directions are per unit
// solid angle (sr^-1); densities of points are per unit area (m^-2). Local
// directions have the normal along +z.
#pragma once

#include <radiant/math.h>

#include <span>
#include <vector>

namespace radiant {

// Uniform over the hemisphere z >= 0: pdf 1 / (2 pi).
Vec3 square_to_uniform_hemisphere(Vec2 u);
float uniform_hemisphere_pdf(Vec3 w);
Vec2 uniform_hemisphere_to_square(Vec3 w);

// Uniform over the whole sphere: pdf 1 / (4 pi).
Vec3 square_to_uniform_sphere(Vec2 u);
float uniform_sphere_pdf();
Vec2 uniform_sphere_to_square(Vec3 w);

// Concentric map of the square onto the unit disk (Shirley and Chiu 1997).
Vec2 square_to_concentric_disk(Vec2 u);

// Cosine-weighted hemisphere: pdf cos(theta) / pi (Malley's method).
Vec3 square_to_cosine_hemisphere(Vec2 u);
float cosine_hemisphere_pdf(Vec3 w);
Vec2 cosine_hemisphere_to_square(Vec3 w);

// Uniform over the cone of directions within theta_max of +z, given as
// one_minus_cos = 1 - cos(theta_max) (passed this way so that tiny cones keep
// their precision): pdf 1 / (2 pi one_minus_cos).
Vec3 square_to_uniform_cone(Vec2 u, float one_minus_cos);
float uniform_cone_pdf(float one_minus_cos);
Vec2 uniform_cone_to_square(Vec3 w, float one_minus_cos);

// Power-cosine lobe about +z: pdf (n + 1) / (2 pi) cos(theta)^n over the
// hemisphere (the sampling density of a Phong lobe). Computed from
// 1 - cos(theta), so that exponents of 1e5 keep their precision.
Vec3 square_to_power_cosine(Vec2 u, float exponent);
float power_cosine_pdf(Vec3 w, float exponent);
Vec2 power_cosine_to_square(Vec3 w, float exponent);

// 1 - cos(theta) = sin^2 / (1 + cos) of a unit direction, without the
// cancellation of 1 - w.z near +z; for w.z <= 0, 1 - w.z.
float one_minus_cos_theta(Vec3 w);
// (1 - x)^n for x = 1 - cos in [0, 1) (0 for x >= 1: cos <= 0), as
// exp(n log1p(-x)): a float cosine
// near 1 has only 24 bits, so cos^n for large n loses n * 6e-8 of relative
// precision, 1% at n = 1e5 (docs/robustness.md).
float pow_one_minus(float x, float exponent);

// Uniform barycentric coordinates (b1, b2) over a triangle, b0 = 1 - b1 - b2
// (the square-root parameterisation, pbrt-v4 SampleUniformTriangle's idea).
Vec2 square_to_uniform_triangle(Vec2 u);
Vec2 uniform_triangle_to_square(Vec2 b);

// Piecewise-constant density on [0, 1) with n equal bins, sampled by
// inversion of its cumulative table. Weights must be finite and >= 0; an
// all-zero function samples uniformly.
class Distribution1D {
 public:
  Distribution1D() = default;
  explicit Distribution1D(std::span<const float> weights);

  int size() const { return static_cast<int>(m_func.size()); }
  // The integral of the unnormalised function over [0, 1).
  double integral() const { return m_integral; }
  // Returns x in [0, 1) with density pdf(x); `bin` receives its bin.
  float sample_continuous(float u, float* pdf, int* bin) const;
  // Picks a bin with probability weight / sum; `u_remapped` receives u
  // rescaled to [0, 1) within the bin, so it can be reused.
  int sample_discrete(float u, float* probability, float* u_remapped = nullptr) const;
  float pdf_continuous(float x) const;  // density over [0, 1)
  float probability(int bin) const;     // discrete probability of a bin

 private:
  std::vector<float> m_func;
  std::vector<double> m_cdf;  // size n + 1, m_cdf[n] = 1
  double m_integral = 0.0;
};

// Piecewise-constant density on [0, 1)^2 over a width x height grid (row-major,
// row 0 at v = 0): a marginal over rows, then a conditional within the row.
class Distribution2D {
 public:
  Distribution2D() = default;
  Distribution2D(std::span<const float> weights, int width, int height);

  // Returns (u, v) in [0, 1)^2 with density *pdf over the unit square.
  Vec2 sample(Vec2 u, float* pdf) const;
  float pdf(Vec2 uv) const;
  double integral() const { return m_marginal.integral(); }

 private:
  std::vector<Distribution1D> m_conditional;
  Distribution1D m_marginal;
};

// Power heuristic with beta = 2 (Veach 1995) for nf samples of density f_pdf
// against ng samples of density g_pdf.
inline float power_heuristic(float nf, float f_pdf, float ng, float g_pdf) {
  const float f = nf * f_pdf, g = ng * g_pdf;
  if (std::isinf(f * f)) return 1.0f;
  const float denom = f * f + g * g;
  return denom > 0.0f ? (f * f) / denom : 0.0f;
}

}  // namespace radiant
