#include "fbsched/observatory/kinematics.hpp"

#include <algorithm>

#include "fbsched/astro/angles.hpp"

namespace fbsched::observatory {

AxisLimits scaled(const AxisLimits& axis, double percent) {
  const double f = percent / 100.0;
  return {axis.speed_deg_s * f, axis.accel_deg_s2 * f, axis.jerk_deg_s3 * f};
}

double jerk_move_time_s(double d, const AxisLimits& axis) {
  if (d <= 0.0) return 0.0;
  const double v = axis.speed_deg_s, j = axis.jerk_deg_s3;
  const double a = std::min(axis.accel_deg_s2, std::sqrt(v * j));  // effective acceleration
  const double d_accel = 2.0 * a * a * a / (j * j);                // acceleration limit first reached
  const double d_speed = v * (v / a + a / j);                      // speed limit first reached
  if (d < d_accel) return 4.0 * std::cbrt(d / (2.0 * j));
  if (d < d_speed) {
    const double vp = 0.5 * a * (std::sqrt(a * a / (j * j) + 4.0 * d / a) - a / j);
    return 2.0 * (vp / a + a / j);
  }
  return d / v + v / a + a / j;
}

double trapezoid_move_time_s(double d, double v, double a) {
  if (d <= 0.0) return 0.0;
  if (d < v * v / a) return 2.0 * std::sqrt(d / a);
  return d / v + v / a;
}

JerkKernel JerkKernel::make(const AxisLimits& axis_deg) {
  const double v = astro::deg2rad(axis_deg.speed_deg_s);
  const double j = astro::deg2rad(axis_deg.jerk_deg_s3);
  const double a = std::min(astro::deg2rad(axis_deg.accel_deg_s2), std::sqrt(v * j));
  JerkKernel k;
  k.j = static_cast<float>(j);
  k.a = static_cast<float>(a);
  k.v = static_cast<float>(v);
  k.inv_a = static_cast<float>(1.0 / a);
  k.a_over_j = static_cast<float>(a / j);
  k.inv_v = static_cast<float>(1.0 / v);
  k.inv_2j = static_cast<float>(0.5 / j);
  k.d_accel = static_cast<float>(2.0 * a * a * a / (j * j));
  k.d_speed = static_cast<float>(v * (v / a + a / j));
  k.t_ramp = static_cast<float>(v / a + a / j);
  return k;
}

TrapezoidKernel TrapezoidKernel::make(double speed_deg_s, double accel_deg_s2) {
  const double v = astro::deg2rad(speed_deg_s), a = astro::deg2rad(accel_deg_s2);
  TrapezoidKernel k;
  k.v = static_cast<float>(v);
  k.a = static_cast<float>(a);
  k.inv_v = static_cast<float>(1.0 / v);
  k.inv_a = static_cast<float>(1.0 / a);
  k.d_speed = static_cast<float>(v * v / a);
  k.v_over_a = static_cast<float>(v / a);
  return k;
}

}  // namespace fbsched::observatory
