// The float spherical rectangle's per-sample accuracy test
// (spherical_rectangle.cpp, docs/lights.md "Spherical rectangle in float"):
// a first-order bound on the rounding error of the sampled local point (x,
// y), as a fraction of the rectangle's extents in units of 2^-24, compared
// with kFloatSampleTolerance. The bound has seven divisions; the test first
// tries a division-free form of it that can only say "within" where the
// bound itself is, and computes the bound only where that form cannot
// decide, so that the decision is the bound's, sample for sample.
#pragma once

#include <radiant/spherical.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace radiant::rectangle_bound {

// What the bound is made of, as the float map computes it for one sample
// (all in the map's unit, the largest offset or extent of the rectangle):
// the numerator num and the sine s of f = num / s, f, q = f^2 - (h / a0)^2,
// the edge-plane terms b0 and b1, the clamped x, the unclamped y, the
// interpolated sines h0 and h1, d = sqrt(d2), d2 = x^2 + h^2, den = 1 - hv^2
// and root = sqrt(den), and the rectangle's extents w and l.
struct Terms {
  float num, s, f, q, b0, b1;
  float x, y, h0, h1, d, d2, den, root;
  float w, l;
};

// The bound itself in float, in the map's order of operations; infinity
// where q or den is not positive or the bound is NaN (the float map is not
// used there).
inline float exact(const Terms& t) {
  const float rel_f = 2.0f * (std::abs(t.b0) + std::abs(t.b1)) / std::abs(t.num) + 1.0f / std::abs(t.s);
  const float err_x = (rel_f * t.f * t.f / t.q + 1.0f) * std::abs(t.x);
  const float err_y = 2.0f * (std::abs(t.h0) + std::abs(t.h1)) * t.d / (t.den * t.root) +
                      std::abs(t.y * t.x) / t.d2 * err_x + std::abs(t.y);
  const float bound = std::max(err_x / t.w, err_y / t.l);
  return bound == bound && t.q > 0.0f && t.den > 0.0f ? bound : std::numeric_limits<float>::infinity();
}

// The float map's sample is accurate enough: exact(t) 2^-24 <= tolerance.
inline bool exact_within(const Terms& t) { return exact(t) * 0x1p-24f <= kFloatSampleTolerance; }

// True only where exact_within(t) is (false says nothing). The bound times
// the denominators |num| |s| q (of err_x) and den root d2 (of err_y) in
// double: sums of products of positive terms, so that it differs from the
// float bound by the float bound's own rounding (a dozen operations, under
// 2^-20 relative) and a margin of 2^-10 covers it. The guards (every term
// within 2^-20 and 2^20 in magnitude or, where it may be, zero; the sines at
// most 2) keep every intermediate of the float bound within float range (no
// overflow, no NaN; underflow errors stay far below the margin times the
// threshold), so the float bound is the real one to that relative accuracy.
inline bool certainly_within(const Terms& t) {
  constexpr float kLow = 0x1p-20f, kHigh = 0x1p20f;
  const float n = std::abs(t.num), s = std::abs(t.s);
  if (!(n >= kLow && s >= kLow && t.q >= kLow && t.den >= kLow && t.root >= kLow && t.d2 >= kLow && t.w >= kLow &&
        t.l >= kLow && t.d >= 0.0f))
    return false;
  if (!(n <= kHigh && s <= kHigh && t.q <= kHigh && t.den <= kHigh && t.root <= kHigh && t.d2 <= kHigh &&
        t.w <= kHigh && t.l <= kHigh && t.d <= kHigh))
    return false;
  if (!(std::abs(t.f) <= kHigh && std::abs(t.x) <= kHigh && std::abs(t.y) <= kHigh)) return false;
  // Sines and cosines (at most 1 but for rounding).
  if (!(std::abs(t.b0) <= 2.0f && std::abs(t.b1) <= 2.0f && std::abs(t.h0) <= 2.0f && std::abs(t.h1) <= 2.0f))
    return false;
  // Threshold: tolerance 2^24 (exact in double), less the margin.
  const double limit = double(kFloatSampleTolerance) * 0x1p24 * (1.0 - 0x1p-10);
  const double b = double(std::abs(t.b0)) + double(std::abs(t.b1));
  const double f2 = double(t.f) * double(t.f);
  const double x = std::abs(double(t.x)), y = std::abs(double(t.y));
  // err_x = ((2 b s + n) f^2 + n s q) |x| / (n s q) = nx / dx.
  const double dx = double(n) * double(s) * double(t.q);
  const double nx = ((2.0 * b * double(s) + double(n)) * f2 + dx) * x;
  if (!(nx <= limit * double(t.w) * dx)) return false;
  // err_y = 2 (|h0| + |h1|) d / (den root) + |y x| / d2 err_x + |y|, times
  // dy = den root d2 dx.
  const double dr = double(t.den) * double(t.root), d2 = double(t.d2);
  const double dy = dr * d2 * dx;
  const double h = double(std::abs(t.h0)) + double(std::abs(t.h1));
  const double ny = 2.0 * h * double(t.d) * d2 * dx + y * x * nx * dr + y * dy;
  return ny <= limit * double(t.l) * dy;
}

// The decision exact_within(t) makes, mostly without its divisions.
inline bool within(const Terms& t) { return certainly_within(t) || exact_within(t); }

}  // namespace radiant::rectangle_bound
