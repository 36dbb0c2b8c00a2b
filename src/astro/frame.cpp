#include "fbsched/astro/frame.hpp"

#include <erfa.h>
#include <erfam.h>

#include <cmath>
#include <limits>

#include "fbsched/astro/time.hpp"

namespace fbsched::astro {
namespace {
constexpr double kAuM = ERFA_DAU;
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

namespace {
// The rotations that depend on sidereal time: ICRS -> (HA, Dec) -> horizon, and the observer's position.
void set_rotation(Frame& f) {
  const double cl = std::cos(f.last_rad), sl = std::sin(f.last_rad);
  const Mat3 rz = {{{cl, sl, 0.0}, {-sl, cl, 0.0}, {0.0, 0.0, 1.0}}};
  f.icrs_to_hadec = mul(rz, f.icrs_to_tod);
  const double sp = std::sin(f.latitude_rad), cp = std::cos(f.latitude_rad);
  // Same components as ERFA eraHd2ae: north = -sin(phi) x + cos(phi) z, east = y, up = cos(phi) x + sin(phi)
  // z.
  const Mat3 hor = {{{-sp, 0.0, cp}, {0.0, 1.0, 0.0}, {cp, 0.0, sp}}};
  f.icrs_to_horizon = mul(hor, f.icrs_to_hadec);
  const double gast = f.last_rad - f.longitude_rad;
  const double cg = std::cos(gast), sg = std::sin(gast);
  const Vec3& x = f.observer_itrs_au;
  f.observer_tod_au = {x[0] * cg - x[1] * sg, x[0] * sg + x[1] * cg, x[2]};
}
}  // namespace

Frame make_frame(const Site& site, double mjd_utc, double dut1_s) {
  Frame f;
  f.mjd_utc = mjd_utc;
  f.latitude_rad = site.latitude_rad();
  const JulianDate tt = tt_jd(mjd_utc);
  const JulianDate ut1 = ut1_jd(mjd_utc, dut1_s);
  // IAU 2000B nutation: 1 mas agreement with 2000A, at a fraction of its cost (we evaluate it often).
  double rnpb[3][3];
  eraPnm00b(tt.d1, tt.d2, rnpb);
  const double gast = eraGst00b(ut1.d1, ut1.d2);
  f.last_rad = wrap_2pi(gast + site.longitude_rad());
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) f.icrs_to_tod[i][j] = rnpb[i][j];

  f.longitude_rad = site.longitude_rad();
  // Observer: WGS84 geodetic -> geocentric (ITRS, m); ITRS ~ Rz(GAST) TOD, ignoring polar motion.
  double xyz[3];
  eraGd2gc(1, site.longitude_rad(), site.latitude_rad(), site.height_m, xyz);
  f.observer_itrs_au = {xyz[0] / kAuM, xyz[1] / kAuM, xyz[2] / kAuM};
  set_rotation(f);
  return f;
}

Frame advance_frame(const Frame& ref, double mjd_utc) {
  // Sidereal time advances at the Earth's rotation rate (IERS 2003: dERA/dUT1 = 2 pi 1.00273781191135448).
  constexpr double kSiderealPerDay = 1.00273781191135448;
  Frame f = ref;
  f.mjd_utc = mjd_utc;
  f.last_rad = wrap_2pi(ref.last_rad + kTwoPi * kSiderealPerDay * (mjd_utc - ref.mjd_utc));
  set_rotation(f);
  return f;
}

namespace {
AltAz altaz_from_horizon_vector(const Vec3& nEu) {
  AltAz out;
  out.alt_rad = std::atan2(nEu[2], std::hypot(nEu[0], nEu[1]));
  out.az_rad = wrap_2pi(std::atan2(nEu[1], nEu[0]));
  return out;
}
}  // namespace

AltAz altaz_from_icrs(const Frame& f, double ra_rad, double dec_rad) {
  return altaz_from_horizon_vector(mul(f.icrs_to_horizon, unit_vector(ra_rad, dec_rad)));
}

AltAz altaz_from_tod(const Frame& f, const Vec3& tod_unit) {
  const Mat3 hor_from_tod = mul(f.icrs_to_horizon, [&] {
    // icrs_to_horizon = H * tod; H = icrs_to_horizon * tod^T.
    Mat3 t{};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) t[i][j] = f.icrs_to_tod[j][i];
    return t;
  }());
  return altaz_from_horizon_vector(mul(hor_from_tod, tod_unit));
}

HaDec hadec_from_icrs(const Frame& f, double ra_rad, double dec_rad) {
  const Vec3 v = mul(f.icrs_to_hadec, unit_vector(ra_rad, dec_rad));
  HaDec out;
  out.ha_rad = wrap_pi(std::atan2(-v[1], v[0]));
  out.dec_rad = std::atan2(v[2], std::hypot(v[0], v[1]));
  return out;
}

void icrs_from_altaz(const Frame& f, double alt_rad, double az_rad, double* ra_rad, double* dec_rad) {
  const double ca = std::cos(alt_rad);
  const Vec3 nEu = {ca * std::cos(az_rad), ca * std::sin(az_rad), std::sin(alt_rad)};
  to_spherical(mul_transpose(f.icrs_to_horizon, nEu), ra_rad, dec_rad);
}

double parallactic_angle(const Frame& f, double ra_rad, double dec_rad) {
  const HaDec hd = hadec_from_icrs(f, ra_rad, dec_rad);
  return eraHd2pa(hd.ha_rad, hd.dec_rad, f.latitude_rad);
}

AltAz altaz_from_hadec(double ha_rad, double dec_rad, double lat_rad) {
  AltAz out;
  eraHd2ae(ha_rad, dec_rad, lat_rad, &out.az_rad, &out.alt_rad);
  return out;
}

HaDec hadec_from_altaz(double alt_rad, double az_rad, double lat_rad) {
  HaDec out;
  eraAe2hd(az_rad, alt_rad, lat_rad, &out.ha_rad, &out.dec_rad);
  out.ha_rad = wrap_pi(out.ha_rad);
  return out;
}

double airmass_plane_parallel(double alt_rad) {
  const double s = std::sin(alt_rad);
  return s > 0.0 ? 1.0 / s : kInf;
}

double airmass_kasten_young(double alt_rad) {
  if (alt_rad <= 0.0) return kInf;
  const double z_deg = 90.0 - rad2deg(alt_rad);
  return 1.0 / (std::cos(deg2rad(z_deg)) + 0.50572 * std::pow(96.07995 - z_deg, -1.6364));
}

double airmass_hardie(double alt_rad) {
  if (alt_rad <= 0.0) return kInf;
  const double sec_z = 1.0 / std::sin(alt_rad);
  const double s = sec_z - 1.0;
  return sec_z - 0.0018167 * s - 0.002875 * s * s - 0.0008083 * s * s * s;
}

}  // namespace fbsched::astro
