// atan2 for the polygon closed forms (integrators/analytic_polygon.cpp),
// inline and with +, -, *, / only, in a fixed order.
//
// The Lambert polygon formula takes one atan2 per edge of a light for every
// camera sample under the control variate; libm's double atan2 is an
// out-of-line call through a run-time choice of body (FMA or SSE2) and was
// 10% of an `auto` render of quad_occlusion (perf). This one is within a few
// double ulp of libm (tests/core/trig_test.cpp) and, with only IEEE
// arithmetic in an order the build keeps (-ffp-contract=off, no
// -ffast-math), gives the same bits on every x86-64 machine. Non-finite
// arguments go to libm, so every input has libm's meaning.
#pragma once

#include <cmath>

namespace radiant {

namespace trig_detail {

// atan(z) for |z| <= tan(pi / 32) = 0.0985 by its series to z^15 (the first
// omitted term, z^17 / 17, is below 5e-19), evaluated by Estrin's scheme:
// pairs of terms combined with z^4 and z^8, about half the chain of
// dependent multiplications of Horner's.
inline double atan_reduced(double z) {
  const double x = z * z, x2 = x * x, x4 = x2 * x2;
  const double a = -1.0 / 3.0 + x * (1.0 / 5.0), b = -1.0 / 7.0 + x * (1.0 / 9.0);
  const double c = -1.0 / 11.0 + x * (1.0 / 13.0);
  const double p = (a + x2 * b) + x4 * (c + x2 * (-1.0 / 15.0));
  return z * (1.0 + x * p);
}

}  // namespace trig_detail

// atan2(y, x) in (-pi, pi], with atan2(+-0, x >= +0) = +-0, atan2(+-0, x <
// 0) = +-pi and atan2(y, +-0) = +-pi/2 for y != 0, as libm.
inline double portable_atan2(double y, double x) {
  const double ay = std::abs(y), ax = std::abs(x);
  if (!(ay <= 1.7976931348623157e308) || !(ax <= 1.7976931348623157e308)) return std::atan2(y, x);
  // With lo = min(|x|, |y|) and hi = max(|x|, |y|), a = lo / hi is in
  // [0, 1] and atan(a) = k pi / 16 + atan(z), z = (a - c) / (1 + a c) = (lo
  // - c hi) / (hi + c lo), c = tan(k pi / 16), for the k whose range
  // [tan((2k - 1) pi / 32), tan((2k + 1) pi / 32)) holds a: |z| <= tan(pi /
  // 32). One division, and no branch on k (random angles would mispredict
  // it).
  constexpr double kTan[5] = {0.0, 0.198912367379658, 0.41421356237309503, 0.6681786379192989, 1.0};
  constexpr double kEdge[4] = {0.09849140335716425, 0.3033466836073424, 0.5345111359507916, 0.8206787908286602};
  const bool steep = ay > ax;
  const double hi = steep ? ay : ax, lo = steep ? ax : ay;
  const int k = int(lo > kEdge[0] * hi) + int(lo > kEdge[1] * hi) + int(lo > kEdge[2] * hi) + int(lo > kEdge[3] * hi);
  const double c = kTan[k], den = hi + c * lo;
  const double z = den > 0.0 ? (lo - c * hi) / den : 0.0;  // atan2(0, 0): 0
  const double angle = double(k) * (3.14159265358979323846 / 16.0) + trig_detail::atan_reduced(z);
  // The octant: atan2 = angle, pi/2 - angle, pi - angle or pi/2 + angle for
  // (steep, x < 0) = (no, no), (yes, no), (no, yes), (yes, yes); then y's sign.
  constexpr double kBase[4] = {0.0, 1.5707963267948966192, 3.14159265358979323846, 1.5707963267948966192};
  constexpr double kSign[4] = {1.0, -1.0, -1.0, 1.0};
  const int octant = int(steep) + 2 * int(std::signbit(x));
  return std::copysign(kBase[octant] + kSign[octant] * angle, y);
}

}  // namespace radiant
