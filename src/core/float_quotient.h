// fl(e / w) <= T without the division, exactly: for the float spherical
// rectangle's accuracy test (spherical_rectangle.cpp), which compares two
// quotients by the rectangle's extents with a threshold once per sample.
#pragma once

#include <bit>
#include <cstdint>

namespace radiant {

// Whether the float quotient e / w (round to nearest) is at most `limit`,
// for floats e and w > 0 and a finite positive float limit T. e / w rounds
// to at most T exactly when e / w < M in reals, M the midpoint of T and the
// next float, i.e. when e < M w; M w is exact in double (25 by 24
// significant bits, far from double's range limits) and never equals a
// float e (M's significand is odd and 25 bits long, so is its product with
// any float's), so that e <= M w decides without a tie. A NaN e gives
// false, as the quotient's comparison does.
constexpr bool float_quotient_at_most(float e, float w, float limit) {
  const double next = double(std::bit_cast<float>(std::bit_cast<uint32_t>(limit) + 1u));
  const double midpoint = 0.5 * (double(limit) + next);
  return double(e) <= midpoint * double(w);
}

}  // namespace radiant
