#include <gtest/gtest.h>

#include <cmath>

#include "fbsched/io/model_config.hpp"
#include "fbsched/sky/brightness.hpp"

namespace fbsched::sky {
namespace {

using astro::deg2rad;

// Hand-built Sun/Moon geometry, so each term can be switched on alone.
astro::SunMoon geometry(double sun_alt_deg, double moon_alt_deg, double phase_angle_deg) {
  astro::SunMoon sm;
  sm.sun.alt_rad = deg2rad(sun_alt_deg);
  sm.sun.az_rad = deg2rad(270.0);
  sm.moon.alt_rad = deg2rad(moon_alt_deg);
  sm.phase_angle_rad = deg2rad(phase_angle_deg);
  sm.illumination = 0.5 * (1.0 + std::cos(sm.phase_angle_rad));
  return sm;
}

class Brightness : public ::testing::Test {
 protected:
  io::Config config;
  SkyBrightnessModel model{io::sky_brightness_from(config), io::bands_from(config)};
  double mag(Band b, const astro::SunMoon& sm, double alt_deg, double moon_sep_deg,
             double az_from_sun_deg) const {
    return model.sky_mag(b, sm, deg2rad(alt_deg), deg2rad(moon_sep_deg), deg2rad(az_from_sun_deg));
  }
};

TEST_F(Brightness, DarkZenithEqualsMDark) {
  const auto dark = geometry(-30.0, -20.0, 90.0);
  for (int b = 0; b < kNumBands; ++b)
    EXPECT_NEAR(mag(static_cast<Band>(b), dark, 90.0, 90.0, 0.0), model.bands()[b].m_dark, 1e-4) << b;
}

TEST_F(Brightness, FullMoonThirtyDegreesAwayBrightensRByMoreThanOneMag) {
  const auto dark = geometry(-30.0, -20.0, 0.0);
  const auto full = geometry(-30.0, 60.0, 0.0);
  const double d = mag(Band::r, dark, 60.0, 30.0, 90.0) - mag(Band::r, full, 60.0, 30.0, 90.0);
  EXPECT_GT(d, 1.0);
  EXPECT_LT(d, 5.0);
}

// Moonlight with the Sun's colours (config/baseline.yaml's sun_mag): the full Moon 45 deg away brightens the
// blue sky far more than the red (sunlight is faint in y against the y airglow), as the ING sky calculator's
// full-Moon table and rubin's sky model have it; with the default colour 1 every band brightens by the V
// ratio, y as much as g.
TEST_F(Brightness, SunColouredMoonlightBrightensBlueSkiesMoreThanRed) {
  const io::Config baseline = io::Config::from_file(FBSCHED_SOURCE_DIR "/config/baseline.yaml");
  const SkyBrightnessModel sun_coloured{io::sky_brightness_from(baseline), io::bands_from(baseline)};
  const auto dark = geometry(-30.0, -20.0, 0.0);
  const auto full = geometry(-30.0, 50.0, 0.0);
  auto brightening = [&](const SkyBrightnessModel& m, Band b) {
    return m.sky_mag(b, dark, deg2rad(60.0), deg2rad(45.0), deg2rad(90.0)) -
           m.sky_mag(b, full, deg2rad(60.0), deg2rad(45.0), deg2rad(90.0));
  };
  double previous = INFINITY;
  for (Band b : {Band::g, Band::r, Band::i, Band::z, Band::y}) {
    const double d = brightening(sun_coloured, b);
    EXPECT_LT(d, previous) << band_name(b);  // redder, less brightened
    previous = d;
  }
  // The ING calculator's full Moon (14 days, La Palma's average over the sky) brightens B 3.7, V 3.3, R 2.7
  // and I 2.4 mag: g between B and V, r and i near R and I (a half magnitude: another site and geometry).
  EXPECT_GT(brightening(sun_coloured, Band::g), 3.0);
  EXPECT_NEAR(brightening(sun_coloured, Band::r), 2.7, 0.5);
  EXPECT_NEAR(brightening(sun_coloured, Band::i), 2.4, 0.5);
  EXPECT_LT(brightening(sun_coloured, Band::y), 1.5);
  // The default's colour 1: y brightens as much as g (over 3 mag), three times the sun-coloured 1.1.
  EXPECT_GT(brightening(model, Band::y), 3.0);
}

TEST_F(Brightness, TwilightBrightensTowardsTheSun) {
  const auto twi = geometry(-12.0, -20.0, 90.0);
  for (Band b : {Band::g, Band::r, Band::z}) {
    const double toward = mag(b, twi, 30.0, 90.0, 0.0);
    const double away = mag(b, twi, 30.0, 90.0, 180.0);
    EXPECT_LT(toward, away - 0.05) << band_name(b);
    // And the twilit zenith is brighter than the dark zenith.
    EXPECT_LT(mag(b, twi, 90.0, 90.0, 0.0), model.bands()[band_index(b)].m_dark - 0.1);
  }
}

TEST_F(Brightness, MonotoneWherePhysicsSaysSo) {
  const auto moon = geometry(-30.0, 45.0, 40.0);
  for (int b = 0; b < kNumBands; ++b) {
    const Band band = static_cast<Band>(b);
    double prev = -1e9;
    // Darker as the Moon gets farther, from beyond the 10 deg core to 90 deg (Rayleigh scattering, 1 + cos^2,
    // brightens again beyond).
    for (double sep = 12.0; sep <= 90.0; sep += 6.0) {
      const double m = mag(band, moon, 60.0, sep, 90.0);
      EXPECT_GE(m, prev - 1e-5) << band_name(band) << " sep " << sep;
      prev = m;
    }
    // Brighter as the Sun rises through twilight.
    prev = 1e9;
    for (double sun = -20.0; sun <= -8.0; sun += 1.0) {
      const double m = mag(band, geometry(sun, -20.0, 90.0), 45.0, 90.0, 30.0);
      EXPECT_LE(m, prev + 1e-5) << band_name(band) << " sun " << sun;
      prev = m;
    }
    // Brighter (airglow) towards the horizon on a dark night; in u only down to ~30 deg, below which
    // extinction (0.47 mag per airmass) outweighs the van Rhijn brightening and the sky darkens again.
    // (This loop once started at the zenith for u and so checked nothing there.)
    const bool u = band == Band::u;
    prev = -1e9;
    int steps = 0;
    for (double alt = u ? 30.0 : 20.0; alt <= 90.0; alt += 5.0, ++steps) {
      const double m = mag(band, geometry(-30.0, -20.0, 90.0), alt, 90.0, 90.0);
      EXPECT_GE(m, prev - 1e-5) << band_name(band) << " alt " << alt;
      prev = m;
    }
    EXPECT_EQ(steps, u ? 13 : 15);
    if (u) {
      EXPECT_GT(mag(band, geometry(-30.0, -20.0, 90.0), 20.0, 90.0, 90.0),
                mag(band, geometry(-30.0, -20.0, 90.0), 30.0, 90.0, 90.0) + 0.03);
    }
    // Brighter with a fuller Moon.
    EXPECT_LT(mag(band, geometry(-30.0, 45.0, 10.0), 60.0, 40.0, 90.0),
              mag(band, geometry(-30.0, 45.0, 100.0), 60.0, 40.0, 90.0));
  }
  // Below the horizon there is no sky brightness.
  EXPECT_TRUE(std::isnan(mag(Band::r, moon, -5.0, 40.0, 0.0)));
}

}  // namespace
}  // namespace fbsched::sky
