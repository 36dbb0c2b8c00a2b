#pragma once
// Branch-free float approximations of exp2, log2 and atan2 that the compiler can vectorise (glibc's scalar
// expf/logf/atan2f calls cannot be, without -ffast-math). Used by the per-time-step kernels over all cells,
// where they are what keeps the conditions of 12,288 cells x 6 bands within the 2 ms budget.
// Accuracy (tested in tests/util): relative 3e-7 for exp2/log2, absolute 2e-7 rad for atan2: far below what
// the models need (1e-6 mag, 0.05 arcsec).
#include <bit>
#include <cstdint>

namespace fbsched::util {

// Value-returning min/max/clamp: std::max's reference return keeps GCC 12 from if-converting, so loops
// that use it do not vectorise.
inline float max_f(float a, float b) {
  return a > b ? a : b;
}
inline float min_f(float a, float b) {
  return a < b ? a : b;
}
inline float clamp_f(float v, float lo, float hi) {
  return v < lo ? lo : (v > hi ? hi : v);
}

// 2^x for x in about [-125, 125] (clamped outside).
inline float fast_exp2(float x) {
  x = max_f(min_f(x, 125.0f), -125.0f);
  // Round to nearest (adding and removing 1.5 * 2^23 drops the fraction) so the remainder f is in
  // [-0.5, 0.5]; then the Taylor series of e^(f ln2) to degree 7.
  const float n = (x + 12582912.0f) - 12582912.0f;
  const float f = (x - n) * 0.693147180559945f;
  const float p =
      1.0f +
      f * (1.0f + f * (0.5f + f * (1.0f / 6 + f * (1.0f / 24 + f * (1.0f / 120 +
                                                                    f * (1.0f / 720 + f * (1.0f / 5040)))))));
  const std::int32_t bits = (static_cast<std::int32_t>(n) + 127) << 23;
  return p * std::bit_cast<float>(bits);
}

// log2(x) for positive, finite, normal x.
inline float fast_log2(float x) {
  const std::int32_t bits = std::bit_cast<std::int32_t>(x);
  std::int32_t e = ((bits >> 23) & 0xFF) - 127;
  float m = std::bit_cast<float>((bits & 0x007FFFFF) | 0x3F800000);  // in [1, 2)
  const bool high = m > 1.41421356f;
  m = high ? m * 0.5f : m;  // now in [0.707, 1.414]
  e = high ? e + 1 : e;
  // ln(m) = 2 atanh(t), t = (m - 1)/(m + 1), |t| <= 0.1716: odd series to t^11.
  const float t = (m - 1.0f) / (m + 1.0f);
  const float t2 = t * t;
  const float ln_m =
      2.0f * t *
      (1.0f + t2 * (1.0f / 3 + t2 * (1.0f / 5 + t2 * (1.0f / 7 + t2 * (1.0f / 9 + t2 * (1.0f / 11))))));
  return static_cast<float>(e) + ln_m * 1.44269504088896f;
}

// Cube root of a positive, finite, normal x with no division: r = x^(-1/3) from the bit pattern (its exponent
// divided by -3, done in float arithmetic, which vectorises where 32-bit integer division does not), then
// three Newton steps r <- r (4 - x r^3) / 3, each squaring the relative error (3e-2 -> 4e-3 -> 4e-5 -> float
// rounding); cbrt(x) = x r^2.
inline float fast_cbrt(float x) {
  const float bits = static_cast<float>(std::bit_cast<std::int32_t>(x));
  // Near (4/3) x bits of 1.0f (the map that fixes 1 and divides the exponent by -3), tuned for the smallest
  // worst-case error of the guess, 3.4 percent.
  float r = std::bit_cast<float>(static_cast<std::int32_t>(1419916000.0f - bits * (1.0f / 3.0f)));
  r = r * (4.0f - x * r * r * r) * (1.0f / 3.0f);
  r = r * (4.0f - x * r * r * r) * (1.0f / 3.0f);
  r = r * (4.0f - x * r * r * r) * (1.0f / 3.0f);
  return x * r * r;
}

inline float fast_exp10(float x) {
  return fast_exp2(x * 3.32192809488736f);
}
inline float fast_log10(float x) {
  return fast_log2(x) * 0.301029995663981f;
}

// atan2(y, x) in (-pi, pi]; atan2(0, 0) = 0.
inline float fast_atan2(float y, float x) {
  const float ax = x < 0.0f ? -x : x, ay = y < 0.0f ? -y : y;
  const bool swap = ay > ax;
  const float num = swap ? ax : ay, den = swap ? ay : ax;
  float z = den > 0.0f ? num / den : 0.0f;  // in [0, 1]
  // Reduce to |z| <= tan(pi/8): atan(z) = pi/4 + atan((z - 1)/(z + 1)).
  const bool big = z > 0.41421356f;
  z = big ? (z - 1.0f) / (z + 1.0f) : z;
  const float z2 = z * z;
  float a =
      z *
      (1.0f + z2 * (-1.0f / 3 +
                    z2 * (1.0f / 5 +
                          z2 * (-1.0f / 7 +
                                z2 * (1.0f / 9 +
                                      z2 * (-1.0f / 11 + z2 * (1.0f / 13 + z2 * (-1.0f / 15 + z2 / 17))))))));
  a = big ? a + 0.785398163397448f : a;
  a = swap ? 1.57079632679490f - a : a;
  a = x < 0.0f ? 3.14159265358979f - a : a;
  return y < 0.0f ? -a : a;
}

// asin and acos through atan2 (inputs clamped to [-1, 1] by the caller).
inline float fast_asin(float s) {
  const float c2 = 1.0f - s * s;
  return fast_atan2(s, c2 > 0.0f ? __builtin_sqrtf(c2) : 0.0f);
}
inline float fast_acos(float c) {
  const float s2 = 1.0f - c * c;
  return fast_atan2(s2 > 0.0f ? __builtin_sqrtf(s2) : 0.0f, c);
}

}  // namespace fbsched::util
