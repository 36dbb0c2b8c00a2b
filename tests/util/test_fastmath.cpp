// The vectorisable approximations against the C library over random inputs.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "fbsched/util/fastmath.hpp"

namespace fbsched::util {
namespace {

TEST(FastMath, Exp2RelativeError) {
  std::mt19937 g(1);
  std::uniform_real_distribution<float> d(-60.0f, 60.0f);
  for (int i = 0; i < 100000; ++i) {
    const float x = d(g);
    const double want = std::exp2(static_cast<double>(x));
    EXPECT_NEAR(fast_exp2(x) / want, 1.0, 3e-7) << x;
  }
  EXPECT_FLOAT_EQ(fast_exp2(0.0f), 1.0f);
  EXPECT_FLOAT_EQ(fast_exp2(3.0f), 8.0f);
}

TEST(FastMath, Log2AbsoluteError) {
  std::mt19937 g(2);
  std::uniform_real_distribution<float> d(-30.0f, 30.0f);
  for (int i = 0; i < 100000; ++i) {
    const float x = std::exp2(d(g));
    EXPECT_NEAR(fast_log2(x), std::log2(static_cast<double>(x)), 3e-6) << x;
  }
  EXPECT_NEAR(fast_log10(1000.0f), 3.0f, 1e-6);
}

TEST(FastMath, Atan2AsinAcos) {
  std::mt19937 g(3);
  std::uniform_real_distribution<float> d(-1.0f, 1.0f);
  for (int i = 0; i < 100000; ++i) {
    const float y = d(g), x = d(g);
    EXPECT_NEAR(fast_atan2(y, x), std::atan2(static_cast<double>(y), static_cast<double>(x)), 5e-7)
        << y << " " << x;
    EXPECT_NEAR(fast_asin(y), std::asin(static_cast<double>(y)), 2e-6);
    EXPECT_NEAR(fast_acos(x), std::acos(static_cast<double>(x)), 2e-6);
  }
  EXPECT_EQ(fast_atan2(0.0f, 0.0f), 0.0f);
  EXPECT_NEAR(fast_atan2(0.0f, -1.0f), 3.14159265f, 1e-6);
  EXPECT_NEAR(fast_atan2(1.0f, 0.0f), 1.5707963f, 1e-6);
}

}  // namespace
}  // namespace fbsched::util

namespace fbsched::util {
namespace {

TEST(FastMath, CbrtRelativeError) {
  double worst = 0.0;
  for (double x = 1e-30; x < 1e30; x *= 1.0137) {
    const float xf = static_cast<float>(x);
    const double ref = std::cbrt(static_cast<double>(xf));
    worst = std::max(worst, std::fabs(fast_cbrt(xf) - ref) / ref);
  }
  EXPECT_LT(worst, 1e-6);
  EXPECT_NEAR(fast_cbrt(27.0f), 3.0f, 3e-6f);
  EXPECT_FLOAT_EQ(fast_cbrt(1.0f), 1.0f);
}

}  // namespace
}  // namespace fbsched::util
