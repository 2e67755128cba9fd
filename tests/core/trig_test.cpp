// trig.h's atan2 against libm's: within a few double ulp over every
// quadrant, ratio and reduction edge, and libm's signs at zeros and its
// results for the arguments handed on (infinite, NaN).
#include <radiant/hash.h>
#include <radiant/trig.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace radiant {
namespace {

// The distance between two doubles in units of the ulp at the second.
double double_ulps(double value, double reference) {
  const double ulp = std::nextafter(std::abs(reference), std::numeric_limits<double>::infinity()) - std::abs(reference);
  return std::abs(value - reference) / std::max(ulp, std::numeric_limits<double>::denorm_min());
}

TEST(PortableTrig, Atan2WithinFourDoubleUlpOfLibm) {
  double worst = 0.0;
  const auto check = [&](double y, double x) {
    const double ours = portable_atan2(y, x), ref = std::atan2(y, x);
    worst = std::max(worst, double_ulps(ours, ref));
    ASSERT_LE(double_ulps(ours, ref), 4.0) << "atan2(" << y << ", " << x << ") = " << ours << ", libm " << ref;
  };
  for (uint64_t i = 0; i < 400000; ++i) {
    const uint64_t h = hash_values(i, 0x5eedu);
    const double y = std::ldexp(bits_to_unit_float(uint32_t(h)) - 0.5, int(h >> 60) - 8);
    const double x = std::ldexp(bits_to_unit_float(uint32_t(h >> 32)) - 0.5, int((h >> 56) & 15) - 8);
    check(y, x);
  }
  // The reduction's range edges, tan((2k + 1) pi / 32), and their neighbours,
  // in every quadrant and both orders.
  for (const double t : {0.09849140335716425, 0.3033466836073424, 0.5345111359507916, 0.8206787908286602, 1.0}) {
    double a = t;
    for (int j = 0; j < 4; ++j, a = std::nextafter(a, 2.0))
      for (const double sy : {1.0, -1.0})
        for (const double sx : {1.0, -1.0}) {
          check(sy * a, sx);
          check(sy, sx * a);
        }
  }
  // Tiny and huge ratios (an arc of a far light; an angle near pi).
  for (const double r : {1e-300, 1e-20, 1e-9, 1e9, 1e20, 1e300}) {
    check(r, 1.0);
    check(1.0, -r);
    check(-r, -1.0);
  }
  SUCCEED() << "worst " << worst << " ulp";
}

TEST(PortableTrig, Atan2HasLibmsZerosAndSpecialValues) {
  const double inf = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
  const double cases[][2] = {{0.0, 1.0}, {-0.0, 1.0}, {0.0, -1.0}, {-0.0, -1.0}, {0.0, 0.0}, {-0.0, 0.0},
                             {0.0, -0.0}, {-0.0, -0.0}, {1.0, 0.0}, {-1.0, 0.0}, {1.0, -0.0}, {inf, 1.0},
                             {1.0, -inf}, {inf, inf}, {-inf, -inf}, {1e-310, 1.0}, {1.0, 1e-310}};
  for (const auto& c : cases) {
    const double ours = portable_atan2(c[0], c[1]), ref = std::atan2(c[0], c[1]);
    EXPECT_EQ(ours, ref) << "atan2(" << c[0] << ", " << c[1] << ")";
    EXPECT_EQ(std::signbit(ours), std::signbit(ref)) << "atan2(" << c[0] << ", " << c[1] << ")";
  }
  EXPECT_TRUE(std::isnan(portable_atan2(nan, 1.0)));
  EXPECT_TRUE(std::isnan(portable_atan2(1.0, nan)));
}

}  // namespace
}  // namespace radiant
