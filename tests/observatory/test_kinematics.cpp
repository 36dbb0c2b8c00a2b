// S-curve and trapezoid move times: closed forms worked out by hand, continuity at the regime boundaries,
// monotonicity, and agreement of the float kernel with the double reference.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "fbsched/astro/angles.hpp"
#include "fbsched/observatory/kinematics.hpp"

namespace fbsched::observatory {
namespace {

const AxisLimits kAlt{3.5, 3.5, 14.0};  // REFERENCE.md section 3 altitude axis

TEST(Kinematics, ShortMoveNeverReachesAcceleration) {
  // d < 2 a^3 / j^2 = 0.4375 deg: pure jerk phases, t = 4 (d / 2j)^(1/3).
  EXPECT_NEAR(jerk_move_time_s(0.2, kAlt), 0.7703427142, 1e-9);
  EXPECT_NEAR(jerk_move_time_s(0.2, kAlt), 4.0 * std::cbrt(0.2 / 28.0), 1e-12);
}

TEST(Kinematics, MediumMoveReachesAccelerationNotSpeed) {
  // 0.4375 < d < v (v/a + a/j) = 4.375 deg. Hand computation: v_p = 2.2444 deg/s, t = 2 (v_p/a + a/j).
  EXPECT_NEAR(jerk_move_time_s(2.0, kAlt), 1.7823884252, 1e-9);
}

TEST(Kinematics, LongMoveCruises) {
  EXPECT_NEAR(jerk_move_time_s(10.0, kAlt), 10.0 / 3.5 + 1.0 + 0.25, 1e-12);
  // The azimuth axis (7, 7, 28) turning 340 deg.
  EXPECT_NEAR(jerk_move_time_s(340.0, {7.0, 7.0, 28.0}), 340.0 / 7.0 + 1.25, 1e-12);
}

TEST(Kinematics, SpeedLimitedBeforeAcceleration) {
  // v < a^2 / j: the effective acceleration is sqrt(v j) and the profile goes from pure jerk straight to
  // cruise.
  const AxisLimits axis{1.0, 10.0, 10.0};
  EXPECT_NEAR(jerk_move_time_s(0.5, axis), 4.0 * std::cbrt(0.5 / 20.0), 1e-12);
  EXPECT_NEAR(jerk_move_time_s(5.0, axis), 5.0 + 2.0 * std::sqrt(0.1), 1e-12);
}

TEST(Kinematics, ContinuousAtRegimeBoundaries) {
  const double d_accel = 2.0 * 3.5 * 3.5 * 3.5 / (14.0 * 14.0);
  const double d_speed = 3.5 * (3.5 / 3.5 + 3.5 / 14.0);
  for (double d : {d_accel, d_speed}) {
    EXPECT_NEAR(jerk_move_time_s(d * (1 - 1e-9), kAlt), jerk_move_time_s(d * (1 + 1e-9), kAlt), 1e-7) << d;
  }
  EXPECT_NEAR(trapezoid_move_time_s(3.0 - 1e-9, 1.5, 0.75), trapezoid_move_time_s(3.0 + 1e-9, 1.5, 0.75),
              1e-7);
}

TEST(Kinematics, MonotonicInDistance) {
  double prev = 0.0;
  for (double d = 1e-4; d < 400.0; d *= 1.01) {
    const double t = jerk_move_time_s(d, kAlt);
    EXPECT_GT(t, prev) << d;
    prev = t;
  }
  EXPECT_EQ(jerk_move_time_s(0.0, kAlt), 0.0);
}

TEST(Kinematics, Trapezoid) {
  EXPECT_NEAR(trapezoid_move_time_s(2.0, 1.5, 0.75), 2.0 * std::sqrt(2.0 / 0.75), 1e-12);
  EXPECT_NEAR(trapezoid_move_time_s(20.0, 1.5, 0.75), 20.0 / 1.5 + 2.0, 1e-12);
}

TEST(Kinematics, ScaleMultipliesAllThree) {
  const AxisLimits s = scaled({10.0, 10.0, 40.0}, 40.0);
  EXPECT_DOUBLE_EQ(s.speed_deg_s, 4.0);
  EXPECT_DOUBLE_EQ(s.accel_deg_s2, 4.0);
  EXPECT_DOUBLE_EQ(s.jerk_deg_s3, 16.0);
}

TEST(Kinematics, FloatKernelMatchesReference) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> log_d(-4.0, std::log10(360.0));
  for (const AxisLimits& axis : {kAlt, AxisLimits{7.0, 7.0, 28.0}, AxisLimits{1.0, 10.0, 10.0}}) {
    const JerkKernel k = JerkKernel::make(axis);
    for (int i = 0; i < 2000; ++i) {
      const double d = std::pow(10.0, log_d(rng));
      const double ref = jerk_move_time_s(d, axis);
      EXPECT_NEAR(k.time_s(static_cast<float>(astro::deg2rad(d))), ref, 2e-6 * ref + 1e-6) << d;
    }
  }
  const TrapezoidKernel tk = TrapezoidKernel::make(1.5, 0.75);
  for (double d : {0.1, 2.9, 3.1, 100.0})
    EXPECT_NEAR(tk.time_s(static_cast<float>(astro::deg2rad(d))), trapezoid_move_time_s(d, 1.5, 0.75), 1e-5);
}

}  // namespace
}  // namespace fbsched::observatory
