#include "fbsched/astro/ephemeris.hpp"

#include <erfa.h>
#include <erfam.h>

#include <cmath>

#include "fbsched/astro/time.hpp"

namespace fbsched::astro {
namespace {

// Fills a Body from its geocentric apparent position in true-of-date axes (au).
Body make_body(const Frame& f, const Vec3& geo_tod_au) {
  Body b;
  b.geo_distance_au = norm(geo_tod_au);
  to_spherical(geo_tod_au, &b.geo_ra_rad, &b.geo_dec_rad);
  const Vec3 topo = {geo_tod_au[0] - f.observer_tod_au[0], geo_tod_au[1] - f.observer_tod_au[1],
                     geo_tod_au[2] - f.observer_tod_au[2]};
  b.distance_au = norm(topo);
  const Vec3 unit = {topo[0] / b.distance_au, topo[1] / b.distance_au, topo[2] / b.distance_au};
  to_spherical(unit, &b.ra_rad, &b.dec_rad);
  const AltAz aa = altaz_from_tod(f, unit);
  b.alt_rad = aa.alt_rad;
  b.az_rad = aa.az_rad;
  b.icrs_unit = mul_transpose(f.icrs_to_tod, unit);
  return b;
}

}  // namespace

Body sun_position(const Frame& f) {
  const JulianDate tt = tt_jd(f.mjd_utc);
  double pvh[2][3], pvb[2][3];
  // TDB ~ TT (differences < 2 ms) is adequate here.
  eraEpv00(tt.d1, tt.d2, pvh, pvb);
  double sun_gcrs[3] = {-pvh[0][0], -pvh[0][1], -pvh[0][2]};
  double dist = 0.0, pnat[3];
  eraPn(sun_gcrs, &dist, pnat);
  // Annual aberration (20.5 arcsec) from the Earth's barycentric velocity, as ERFA eraApcs sets it up.
  double v[3];
  double v2 = 0.0;
  for (int i = 0; i < 3; ++i) {
    v[i] = pvb[1][i] * ERFA_AULT / ERFA_DAYSEC;
    v2 += v[i] * v[i];
  }
  double ppr[3];
  eraAb(pnat, v, dist, std::sqrt(1.0 - v2), ppr);
  const Vec3 app = {ppr[0] * dist, ppr[1] * dist, ppr[2] * dist};
  return make_body(f, mul(f.icrs_to_tod, app));
}

Body moon_position(const Frame& f) {
  const JulianDate tt = tt_jd(f.mjd_utc);
  double pv[2][3];
  // eraMoon98 (Meeus 1998 ch. 47 series): geocentric GCRS, au; ~10 arcsec accuracy. Its aberration
  // relative to the Earth (~0.7 arcsec) is negligible.
  eraMoon98(tt.d1, tt.d2, pv);
  const Vec3 gcrs = {pv[0][0], pv[0][1], pv[0][2]};
  return make_body(f, mul(f.icrs_to_tod, gcrs));
}

SunMoon sun_moon(const Frame& f) {
  SunMoon out;
  out.sun = sun_position(f);
  out.moon = moon_position(f);
  out.elongation_rad =
      separation(out.sun.geo_ra_rad, out.sun.geo_dec_rad, out.moon.geo_ra_rad, out.moon.geo_dec_rad);
  const double rs = out.sun.geo_distance_au, rm = out.moon.geo_distance_au;
  const double psi = out.elongation_rad;
  out.phase_angle_rad = std::atan2(rs * std::sin(psi), rm - rs * std::cos(psi));
  out.illumination = 0.5 * (1.0 + std::cos(out.phase_angle_rad));
  return out;
}

}  // namespace fbsched::astro
