#include <erfa.h>
#include <erfam.h>
#include <gtest/gtest.h>

#include <array>
#include <random>

#include "fbsched/astro/angles.hpp"
#include "fbsched/astro/ephemeris.hpp"
#include "fbsched/astro/frame.hpp"
#include "fbsched/util/error.hpp"

namespace fbsched::astro {
namespace {

TEST(Frame, AltAzRoundTripOverRandomDirectionsAndTimes) {
  const Site site;
  std::mt19937_64 g(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 2000; ++i) {
    const Frame f = make_frame(site, 60980.0 + 3650.0 * u(g));
    const double ra = kTwoPi * u(g), dec = std::asin(2.0 * u(g) - 1.0);
    const AltAz aa = altaz_from_icrs(f, ra, dec);
    double ra2, dec2;
    icrs_from_altaz(f, aa.alt_rad, aa.az_rad, &ra2, &dec2);
    EXPECT_LT(separation(ra, dec, ra2, dec2), 1e-10);
    // The matrix route agrees with ERFA's eraHd2ae on the hour angle and declination of date.
    const HaDec hd = hadec_from_icrs(f, ra, dec);
    const AltAz bb = altaz_from_hadec(hd.ha_rad, hd.dec_rad, f.latitude_rad);
    EXPECT_NEAR(bb.alt_rad, aa.alt_rad, 1e-10);
    EXPECT_LT(std::fabs(wrap_pi(bb.az_rad - aa.az_rad)) * std::cos(aa.alt_rad), 1e-9);
    const HaDec back = hadec_from_altaz(aa.alt_rad, aa.az_rad, f.latitude_rad);
    EXPECT_LT(std::fabs(wrap_pi(back.ha_rad - hd.ha_rad)) * std::cos(hd.dec_rad), 1e-9);
  }
}

TEST(Frame, MeridianAndZenith) {
  const Site site;
  const Frame f = make_frame(site, 60981.125);
  // The zenith direction has altitude 90 deg and hour angle 0.
  double ra, dec;
  icrs_from_altaz(f, 0.5 * kPi, 0.0, &ra, &dec);
  const HaDec hd = hadec_from_icrs(f, ra, dec);
  EXPECT_NEAR(hd.ha_rad, 0.0, 1e-9);
  EXPECT_NEAR(rad2deg(hd.dec_rad), site.latitude_deg, 1e-7);
  // Parallactic angle is zero on the meridian south of the zenith and positive to the west.
  double ra_w, dec_w;
  icrs_from_altaz(f, deg2rad(60.0), deg2rad(270.0), &ra_w, &dec_w);
  EXPECT_GT(parallactic_angle(f, ra_w, dec_w), 0.0);
}

TEST(Frame, SiderealTimeMatchesErfaGmst) {
  // LAST - longitude is the Greenwich apparent sidereal time: within the equation of the equinoxes (< 1.2 s)
  // of the mean sidereal time eraGmst06.
  const Site site;
  const double mjd = 60981.125;
  const Frame f = make_frame(site, mjd);
  double tt1, tt2, tai1, tai2;
  eraUtctai(2400000.5, mjd, &tai1, &tai2);
  eraTaitt(tai1, tai2, &tt1, &tt2);
  const double gmst = eraGmst06(2400000.5, mjd, tt1, tt2);
  EXPECT_LT(std::fabs(wrap_pi(f.last_rad - site.longitude_rad() - gmst)), deg2rad(1.2 * 15.0 / 3600.0));
}

TEST(Airmass, FormulasAgreeNearZenithAndDivergeAtHorizon) {
  EXPECT_DOUBLE_EQ(airmass_plane_parallel(0.5 * kPi), 1.0);
  EXPECT_NEAR(airmass_kasten_young(0.5 * kPi), 1.0, 1e-3);
  EXPECT_NEAR(airmass_hardie(0.5 * kPi), 1.0, 1e-12);
  const double alt30 = deg2rad(30.0);
  EXPECT_NEAR(airmass_plane_parallel(alt30), 2.0, 1e-12);
  EXPECT_NEAR(airmass_kasten_young(alt30), 1.9927, 2e-3);
  EXPECT_NEAR(airmass_hardie(alt30), 1.9927, 2e-3);
  EXPECT_TRUE(std::isinf(airmass_plane_parallel(-0.1)));
  EXPECT_LT(airmass_kasten_young(deg2rad(1.0)), 40.0);
}

TEST(Site, ValidatesRanges) {
  Site s;
  s.latitude_deg = 95.0;
  EXPECT_THROW(s.validate(), Error);
  s = Site{};
  s.height_m = -1000.0;
  EXPECT_THROW(s.validate(), Error);
  EXPECT_NO_THROW(Site{}.validate());
  // Local mean noon at Cerro Pachon is 16:43 UTC.
  EXPECT_NEAR(Site{}.local_noon_day_fraction() * 24.0, 12.0 + 70.74941 / 15.0, 1e-9);
}

TEST(Ephemeris, MeeusWorkedExamples) {
  // Meeus (1998) Example 47.a: Moon on 1992 April 12, 0h TD, apparent alpha = 134.688470, delta = 13.768368
  // deg; Example 48.a: illuminated fraction 0.6786. Geocentric, so compare the geocentric place; TT - UTC
  // = 59.184 s.
  const double mjd_utc = 48724.0 - 59.184 / 86400.0;
  const SunMoon sm = sun_moon(make_frame(Site{}, mjd_utc));
  EXPECT_NEAR(rad2deg(sm.moon.geo_ra_rad), 134.688470, 0.01);
  EXPECT_NEAR(rad2deg(sm.moon.geo_dec_rad), 13.768368, 0.01);
  EXPECT_NEAR(sm.illumination, 0.6786, 0.002);
  EXPECT_NEAR(sm.moon.geo_distance_au * ERFA_DAU / 1000.0, 368409.7, 50.0);
  // Example 25.b: Sun on 1992 October 13.0 TD, apparent alpha = 13h13m30.749s, delta = -7d47'01.74".
  const SunMoon s2 = sun_moon(make_frame(Site{}, 48908.0 - 59.184 / 86400.0));
  EXPECT_NEAR(rad2deg(s2.sun.geo_ra_rad), 198.378121, 0.002);
  EXPECT_NEAR(rad2deg(s2.sun.geo_dec_rad), -7.783817, 0.002);
}

}  // namespace
}  // namespace fbsched::astro

namespace {

TEST(Frame, AdvancedFrameMatchesAFreshOneWithinMilliarcseconds) {
  const fbsched::astro::Site site;
  const double t0 = 60981.10;
  const fbsched::astro::Frame ref = fbsched::astro::make_frame(site, t0);
  for (double dt_min : {0.5, 5.0, 15.0}) {
    const double t = t0 + dt_min / 1440.0;
    const fbsched::astro::Frame a = fbsched::astro::advance_frame(ref, t),
                                b = fbsched::astro::make_frame(site, t);
    EXPECT_NEAR(std::remainder(a.last_rad - b.last_rad, 2 * M_PI), 0.0, 1e-8) << dt_min;  // 2 mas
    for (double ra : {0.3, 2.0, 4.5})
      for (double dec : {-1.2, -0.5, 0.2}) {
        const auto x = fbsched::astro::altaz_from_icrs(a, ra, dec),
                   y = fbsched::astro::altaz_from_icrs(b, ra, dec);
        EXPECT_NEAR(x.alt_rad, y.alt_rad, 5e-8);
        EXPECT_NEAR(std::remainder(x.az_rad - y.az_rad, 2 * M_PI) * std::cos(x.alt_rad), 0.0, 5e-8);
      }
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(a.observer_tod_au[k], b.observer_tod_au[k], 1e-12);
  }
}

// Shoemake's rotations: orthonormal with determinant +1, and uniform over SO(3), so that the image of any
// axis is uniform on the sphere: each of its components has mean 0 and mean square 1/3.
TEST(Angles, UniformRotationIsARotationSpreadOverTheSphere) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  constexpr int kDraws = 40000;
  std::array<double, 3> mean{}, mean_sq{};
  for (int i = 0; i < kDraws; ++i) {
    const fbsched::astro::Mat3 r = fbsched::astro::uniform_rotation(u(rng), u(rng), u(rng));
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) {
        const double rrt = r[a][0] * r[b][0] + r[a][1] * r[b][1] + r[a][2] * r[b][2];
        ASSERT_NEAR(rrt, a == b ? 1.0 : 0.0, 1e-12);
      }
    const double det = r[0][0] * (r[1][1] * r[2][2] - r[1][2] * r[2][1]) -
                       r[0][1] * (r[1][0] * r[2][2] - r[1][2] * r[2][0]) +
                       r[0][2] * (r[1][0] * r[2][1] - r[1][1] * r[2][0]);
    ASSERT_NEAR(det, 1.0, 1e-12);
    const fbsched::astro::Vec3 z = fbsched::astro::mul(r, fbsched::astro::Vec3{0.0, 0.0, 1.0});
    for (int a = 0; a < 3; ++a) {
      mean[a] += z[a] / kDraws;
      mean_sq[a] += z[a] * z[a] / kDraws;
    }
  }
  // Standard errors: 1/sqrt(3 N) = 0.003 for the means, sqrt(4/45 / N) = 0.0015 for the mean squares.
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(mean[a], 0.0, 0.012);
    EXPECT_NEAR(mean_sq[a], 1.0 / 3.0, 0.006);
  }
}

}  // namespace
