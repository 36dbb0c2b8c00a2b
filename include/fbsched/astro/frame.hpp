#pragma once
// The site's reference frame at one instant: sidereal time, precession-nutation and the rotation from ICRS
// directions to the local horizon. Build one per time step and apply it to many directions: each
// conversion is then a 3x3 matrix product, with no trigonometry but the final angles.
#include "fbsched/astro/angles.hpp"
#include "fbsched/astro/site.hpp"

namespace fbsched::astro {

struct Frame {
  double mjd_utc = 0.0;
  double latitude_rad = 0.0;
  double last_rad = 0.0;  // local apparent sidereal time
  double longitude_rad = 0.0;
  Vec3 observer_itrs_au{};  // geocentric position of the observer, Earth-fixed axes, au
  Mat3 icrs_to_tod{};       // ICRS -> true equator and equinox of date (IAU 2000B bias-precession-nutation)
  Mat3 icrs_to_hadec{};     // rows give (cos h cos d, -sin h cos d, sin d) of date
  Mat3 icrs_to_horizon{};   // rows give the (north, east, up) components
  Vec3 observer_tod_au{};   // geocentric position of the observer, true-of-date equatorial axes, au
};

// The frame at mjd_utc; dut1_s is UT1 - UTC. Ignores polar motion (< 0.5 arcsec).
Frame make_frame(const Site& site, double mjd_utc, double dut1_s = 0.0);
// The frame at mjd_utc from one computed minutes earlier: the Earth's rotation advanced, precession-nutation
// kept (it moves directions by < 0.001 arcsec in 5 minutes). No ERFA calls: the simulator needs several
// frames per visit.
Frame advance_frame(const Frame& ref, double mjd_utc);

struct AltAz {
  double alt_rad = 0.0;
  double az_rad = 0.0;  // north = 0, east = pi/2
};
struct HaDec {
  double ha_rad = 0.0;   // in [-pi, pi), positive west of the meridian
  double dec_rad = 0.0;  // declination of date
};

// Topocentric, unrefracted; ICRS RA/Dec of a distant source (annual aberration and parallax ignored).
AltAz altaz_from_icrs(const Frame& f, double ra_rad, double dec_rad);
HaDec hadec_from_icrs(const Frame& f, double ra_rad, double dec_rad);
void icrs_from_altaz(const Frame& f, double alt_rad, double az_rad, double* ra_rad, double* dec_rad);
// Alt/az from a unit vector in true-of-date equatorial axes (for the Sun and Moon).
AltAz altaz_from_tod(const Frame& f, const Vec3& tod_unit);
// Parallactic angle (ERFA eraHd2pa): positive when the source is west of the meridian.
double parallactic_angle(const Frame& f, double ra_rad, double dec_rad);
// Alt/az from hour angle and declination at latitude lat_rad (ERFA eraHd2ae) and back.
AltAz altaz_from_hadec(double ha_rad, double dec_rad, double lat_rad);
HaDec hadec_from_altaz(double alt_rad, double az_rad, double lat_rad);

// Airmass: plane parallel 1/sin(alt) (used for output, as rubin_scheduler and MAF do); Kasten & Young (1989);
// Hardie (1962). All return +infinity at or below the horizon.
double airmass_plane_parallel(double alt_rad);
double airmass_kasten_young(double alt_rad);
double airmass_hardie(double alt_rad);

}  // namespace fbsched::astro
