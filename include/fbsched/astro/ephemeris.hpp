#pragma once
// Apparent positions of the Sun and Moon (ERFA eraEpv00 and eraMoon98), geocentric and topocentric.
#include "fbsched/astro/frame.hpp"

namespace fbsched::astro {

struct Body {
  // Topocentric apparent place, true equator and equinox of date.
  double ra_rad = 0.0;
  double dec_rad = 0.0;
  double alt_rad = 0.0;  // unrefracted
  double az_rad = 0.0;
  double distance_au = 0.0;  // topocentric
  // Geocentric apparent place, true equator and equinox of date.
  double geo_ra_rad = 0.0;
  double geo_dec_rad = 0.0;
  double geo_distance_au = 0.0;
  // Topocentric direction in ICRS axes, to compare with ICRS sky positions.
  Vec3 icrs_unit{};
};

struct SunMoon {
  Body sun;
  Body moon;
  double elongation_rad = 0.0;   // geocentric Sun-Moon elongation psi
  double phase_angle_rad = 0.0;  // Sun-Moon-Earth angle i (0 = full Moon), Meeus 48.3
  double illumination = 0.0;     // illuminated fraction k = (1 + cos i) / 2
};

SunMoon sun_moon(const Frame& frame);
// Sun alone (cheaper: for twilight root finding).
Body sun_position(const Frame& frame);
Body moon_position(const Frame& frame);

}  // namespace fbsched::astro
