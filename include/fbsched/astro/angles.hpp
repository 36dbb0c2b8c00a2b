#pragma once
// Angle constants and small vector helpers. Angles are radians inside the library, degrees at the edges.
#include <array>
#include <cmath>
#include <numbers>

namespace fbsched::astro {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kTwoPi = 2.0 * std::numbers::pi;
inline constexpr double kDegToRad = std::numbers::pi / 180.0;
inline constexpr double kRadToDeg = 180.0 / std::numbers::pi;
inline constexpr double kSecondsPerDay = 86400.0;
// One sidereal day in SI seconds (IERS Conventions 2010: 86164.0905 s): the time for an hour angle to grow
// by 2 pi.
inline constexpr double kSiderealDay_s = 86164.0905;
// Modified Julian Date zero point as a Julian Date.
inline constexpr double kMjdZeroJd = 2400000.5;

inline constexpr double deg2rad(double deg) {
  return deg * kDegToRad;
}
inline constexpr double rad2deg(double rad) {
  return rad * kRadToDeg;
}

// Wraps an angle into [0, 2 pi).
inline double wrap_2pi(double a) {
  a = std::fmod(a, kTwoPi);
  return a < 0 ? a + kTwoPi : a;
}
// Wraps an angle into [-pi, pi).
inline double wrap_pi(double a) {
  return wrap_2pi(a + kPi) - kPi;
}

using Vec3 = std::array<double, 3>;
using Mat3 = std::array<std::array<double, 3>, 3>;

inline Vec3 unit_vector(double lon_rad, double lat_rad) {
  const double c = std::cos(lat_rad);
  return {c * std::cos(lon_rad), c * std::sin(lon_rad), std::sin(lat_rad)};
}
inline double dot(const Vec3& a, const Vec3& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
inline double norm(const Vec3& a) {
  return std::sqrt(dot(a, a));
}
inline Vec3 mul(const Mat3& m, const Vec3& v) {
  return {dot(m[0], v), dot(m[1], v), dot(m[2], v)};
}
inline Vec3 mul_transpose(const Mat3& m, const Vec3& v) {
  return {m[0][0] * v[0] + m[1][0] * v[1] + m[2][0] * v[2], m[0][1] * v[0] + m[1][1] * v[1] + m[2][1] * v[2],
          m[0][2] * v[0] + m[1][2] * v[1] + m[2][2] * v[2]};
}
inline Mat3 mul(const Mat3& a, const Mat3& b) {
  Mat3 r{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
  return r;
}
// A rotation drawn uniformly over SO(3) from three uniforms in [0, 1) (Shoemake 1992, "Uniform random
// rotations", Graphics Gems III: the unit quaternion (sqrt(1-u1) sin 2pi u2, sqrt(1-u1) cos 2pi u2,
// sqrt(u1) sin 2pi u3, sqrt(u1) cos 2pi u3) is uniform on the 3-sphere).
inline Mat3 uniform_rotation(double u1, double u2, double u3) {
  const double a = std::sqrt(1.0 - u1), b = std::sqrt(u1);
  const double x = a * std::sin(2.0 * kPi * u2), y = a * std::cos(2.0 * kPi * u2);
  const double z = b * std::sin(2.0 * kPi * u3), w = b * std::cos(2.0 * kPi * u3);
  return Mat3{{{1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y - z * w), 2.0 * (x * z + y * w)},
               {2.0 * (x * y + z * w), 1.0 - 2.0 * (x * x + z * z), 2.0 * (y * z - x * w)},
               {2.0 * (x * z - y * w), 2.0 * (y * z + x * w), 1.0 - 2.0 * (x * x + y * y)}}};
}
// Longitude in [0, 2 pi) and latitude of a vector.
inline void to_spherical(const Vec3& v, double* lon_rad, double* lat_rad) {
  *lon_rad = wrap_2pi(std::atan2(v[1], v[0]));
  *lat_rad = std::atan2(v[2], std::hypot(v[0], v[1]));
}
// Great-circle distance (robust at small and large angles).
inline double separation(const Vec3& a, const Vec3& b) {
  const Vec3 c = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
  return std::atan2(norm(c), dot(a, b));
}
inline double separation(double lon1, double lat1, double lon2, double lat2) {
  return separation(unit_vector(lon1, lat1), unit_vector(lon2, lat2));
}

}  // namespace fbsched::astro
