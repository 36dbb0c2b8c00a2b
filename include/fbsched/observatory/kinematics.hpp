#pragma once
// Rest-to-rest move times of one axis (REFERENCE.md section 3; rubin_scheduler model_observatory/jerk.py and
// kinem_model.py). A mount axis follows a jerk-limited "S-curve": the acceleration ramps at the maximum jerk
// up to the maximum acceleration, holds, ramps down as the speed reaches its maximum, cruises, and mirrors
// all of that to stop. The dome's axes have no jerk limit (a trapezoidal speed profile).
#include <cmath>

#include "fbsched/util/fastmath.hpp"

namespace fbsched::observatory {

struct AxisLimits {
  double speed_deg_s = 0.0;
  double accel_deg_s2 = 0.0;
  double jerk_deg_s3 = 0.0;  // 0 for an axis with no jerk limit (trapezoidal profile)
};

// AxisLimits with speed, acceleration and jerk all multiplied by percent/100 (rubin's tma_movement()).
AxisLimits scaled(const AxisLimits& axis, double percent);

// Closed-form time (s) of a rest-to-rest move of distance_deg >= 0 under the S-curve of axis (jerk > 0).
// Four regimes, by the distance: (1) neither the acceleration nor the speed limit is reached, t = 4
// (d/2j)^(1/3); (2) the acceleration limit but not the speed, t = 2 (v_p/a + a/j) with d = v_p (v_p/a + a/j);
// (3) both, t = d/v + v/a + a/j. When v < a^2/j the acceleration limit cannot be reached before the speed one
// and the effective acceleration is sqrt(v j), which makes regime 2 empty and regime 3 t = d/v + 2 sqrt(v/j).
double jerk_move_time_s(double distance_deg, const AxisLimits& axis);

// Closed-form time of a rest-to-rest move with speed and acceleration limits only (a trapezoidal profile).
double trapezoid_move_time_s(double distance_deg, double speed_deg_s, double accel_deg_s2);

// The same S-curve time in float, branch-free, for the vectorised slew kernel over every cell; distances in
// radians. Precomputes the regime boundaries once per axis.
struct JerkKernel {
  float j = 0.0f, a = 0.0f, v = 0.0f;  // rad/s^3, rad/s^2 (effective), rad/s
  float inv_a = 0.0f, a_over_j = 0.0f, inv_v = 0.0f, inv_2j = 0.0f;
  float d_accel = 0.0f;  // distance below which the acceleration limit is not reached
  float d_speed = 0.0f;  // distance below which the speed limit is not reached
  float t_ramp =
      0.0f;  // v/a + a/j, the time of the acceleration (and of the deceleration) phase at full speed

  static JerkKernel make(const AxisLimits& axis_deg);

  float time_s(float d_rad) const {
    // Regime 1: 4 (d / 2j)^(1/3) (fast_cbrt vectorises; cbrtf does not). d = 0 gives ~2e-10 s.
    const float t1 = 4.0f * util::fast_cbrt(util::max_f(d_rad * inv_2j, 1e-30f));
    // Regime 2: peak speed v_p from v_p^2/a + v_p a/j = d.
    const float disc = a_over_j * a_over_j + 4.0f * d_rad * inv_a;
    const float vp = 0.5f * a * (std::sqrt(disc) - a_over_j);
    const float t2 = 2.0f * (vp * inv_a + a_over_j);
    // Regime 3: cruise at full speed.
    const float t3 = d_rad * inv_v + t_ramp;
    const float t12 = d_rad < d_accel ? t1 : t2;
    return d_rad < d_speed ? t12 : t3;
  }
};

// Float trapezoidal profile for the full dome model; distances in radians.
struct TrapezoidKernel {
  float v = 0.0f, a = 0.0f, inv_v = 0.0f, inv_a = 0.0f, d_speed = 0.0f, v_over_a = 0.0f;
  static TrapezoidKernel make(double speed_deg_s, double accel_deg_s2);
  float time_s(float d_rad) const {
    const float t_short = 2.0f * std::sqrt(d_rad * inv_a);
    const float t_long = d_rad * inv_v + v_over_a;
    return d_rad < d_speed ? t_short : t_long;
  }
};

}  // namespace fbsched::observatory
