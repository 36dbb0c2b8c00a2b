#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "fbsched/io/config.hpp"
#include "fbsched/io/model_config.hpp"

namespace fbsched::io {
namespace {

std::string error_of(const std::string& yaml) {
  try {
    const Config c = Config::from_text(yaml, "my.yaml");
    site_from(c);
    footprint_from(c);
    weather_params_from(c);
    bands_from(c);
    grid_from(c);
    survey_start_from(c);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(Config, DefaultsBuildEveryModel) {
  const Config c;
  EXPECT_EQ(site_from(c).name, "LSST");
  EXPECT_DOUBLE_EQ(site_from(c).latitude_deg, -30.244628);
  EXPECT_DOUBLE_EQ(survey_start_from(c), 60980.5);
  EXPECT_EQ(grid_from(c).nside(), 32);
  EXPECT_EQ(footprint_from(c).regions.size(), 4u);
  EXPECT_DOUBLE_EQ(bands_from(c)[2].cm, 24.602134);
  EXPECT_FALSE(c.overridden());
}

TEST(Config, OverridesASubset) {
  const Config c = Config::from_text("site:\n  latitude_deg: -24.6\nsky_grid: {nside: 64}\n", "my.yaml");
  EXPECT_DOUBLE_EQ(site_from(c).latitude_deg, -24.6);
  EXPECT_DOUBLE_EQ(site_from(c).longitude_deg, -70.74941);  // untouched
  EXPECT_EQ(grid_from(c).nside(), 64);
  EXPECT_EQ(c.origin("site.latitude_deg"), "my.yaml:2");
  EXPECT_TRUE(c.overridden());
}

TEST(Config, ErrorsNameTheKeyAndTheLine) {
  EXPECT_EQ(error_of("site:\n  latitud_deg: 3\n"), "unknown config key 'site.latitud_deg' (my.yaml:2)");
  EXPECT_EQ(error_of("sitex: 1\n"), "unknown config key 'sitex' (my.yaml:1)");
  EXPECT_EQ(error_of("site:\n  latitude_deg: north\n"),
            "config key 'site.latitude_deg' (my.yaml:2): expected a number, got text");
  EXPECT_EQ(error_of("site: 3\n"), "config key 'site' (my.yaml:1): expected a mapping, got a number");
  EXPECT_EQ(error_of("\n\nsite:\n  latitude_deg: 95\n"),
            "config key 'site.latitude_deg' (my.yaml:4): 95 is out of range [-90, 90]");
  EXPECT_EQ(error_of("sky_grid:\n  nside: 33\n"),
            "config key 'sky_grid.nside' (my.yaml:2): 33 is not a power of two");
  EXPECT_EQ(error_of("survey:\n  start: 2025-02-30\n"),
            "config key 'survey.start' (my.yaml:2): impossible date '2025-02-30'");
  EXPECT_EQ(error_of("footprint:\n  regions:\n    - {name: A, dec_min_deg: 0}\n"),
            "config key 'footprint.regions[0].dec_max_deg' (my.yaml:3): missing");
  EXPECT_NE(error_of("site: [1, 2\n").find("my.yaml:"), std::string::npos);  // invalid YAML names the line
  EXPECT_EQ(error_of("downtime:\n  scheduled:\n    - {night: 10, nights: 0}\n"),
            "config key 'downtime.scheduled[0].nights' (my.yaml:3): 0 is out of range [1, 10000]");
}

TEST(Config, DumpIsCompleteAndRoundTrips) {
  const Config defaults;
  EXPECT_NE(defaults.dump().find("latitude_deg: -30.244628"), std::string::npos);
  // The dump of an overridden configuration loads back to the same effective values.
  const Config c =
      Config::from_text("site: {height_m: 100}\nbands: {r: {exposure_s: 30, nexp: 1}}\n", "a.yaml");
  const Config again = Config::from_text(c.dump(), "dump.yaml");
  EXPECT_EQ(again.flatten(), c.flatten());
  EXPECT_DOUBLE_EQ(site_from(again).height_m, 100.0);
  EXPECT_EQ(bands_from(again)[2].nexp, 1);
  // And the default dump is itself a valid override of everything.
  EXPECT_EQ(Config::from_text(defaults.dump(), "d.yaml").flatten(), defaults.flatten());
}

TEST(Config, MissingFile) {
  try {
    Config::from_file("/nonexistent/fbsched.yaml");
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "config file '/nonexistent/fbsched.yaml' not found");
  }
}

}  // namespace
}  // namespace fbsched::io

namespace fbsched::io {
namespace {

// Bands of a telescope's own names (issue 27): a band not among the LSST's gives its own photometry, takes
// the moonlight colour and twilight of the LSST band nearest in wavelength, and the built-in programmes keep
// only the bands the telescope has.
const char* kBvri =
    "band_names: [B, V, R, I]\n"
    "bands:\n"
    "  B: {cm: 23.0, dcm_inf: 0.1, lambda_eff_nm: 440.0, k_atm: 0.25, m_dark: 22.7}\n"
    "  V: {zeropoint_mag: 25.0, lambda_eff_nm: 545.0, k_atm: 0.14, m_dark: 21.8, moon_colour: 2.0}\n"
    "  R: {cm: 23.5, dcm_inf: 0.05, lambda_eff_nm: 641.0, k_atm: 0.10, m_dark: 20.9, exposure_s: 60.0,"
    " nexp: 1}\n"
    "  I: {cm: 23.2, dcm_inf: 0.03, lambda_eff_nm: 798.0, k_atm: 0.06, m_dark: 19.9}\n"
    "observatory: {filter_slots: 4}\n"
    "footprint:\n"
    "  regions:\n"
    "    - {name: WFD, dec_min_deg: -90.0, dec_max_deg: 30.0, abs_gal_lat_max_deg: 90.0,"
    " abs_ecl_lat_max_deg: 90.0, weights: [0.5, 1.0, 1.0, 0.25]}\n"
    "  dd_fields: []\n"
    "scheduler:\n"
    "  regions: [{region: WFD, nightly_cap: 2, pairs: true, no_uy: false, no_uy_second_visit: false}]\n";

// Moonlight with the Sun's colour (sun_mag): c_b = 10^(-0.4 [(M_sun,b - M_sun,V) - (m_dark,b - V_dark)]),
// V_dark = 22.50 - 1.08574 ln(dark_zenith_nl / 34.08). A band with the Sun's V colour and the V reference's
// own dark sky is lit as V is (1); a band as bright in the Sun as V but 2.5 mag brighter in its dark sky is
// lit 10 times less; the default LSST bands keep 1; a band without either takes 1.
TEST(BandsConfig, MoonlightColourFromTheSunsMagnitude) {
  const double v_dark = 22.50 - 1.08574 * std::log(79.0 / 34.08);  // 21.587
  EXPECT_NEAR(v_dark, 21.587, 0.001);
  const Config c = Config::from_text(fmt::format("bands:\n  r: {{sun_mag: 4.82, m_dark: {0}}}\n"
                                                 "  i: {{sun_mag: 4.82, m_dark: {1}}}\n"
                                                 "  z: {{sun_mag: 5.82, m_dark: {0}}}\n",
                                                 v_dark, v_dark - 2.5),
                                     "sun.yaml");
  const sky::BandTable t = bands_from(c);
  EXPECT_NEAR(t[2].moon_colour, 1.0, 1e-9);
  EXPECT_NEAR(t[3].moon_colour, 0.1, 1e-9);
  EXPECT_NEAR(t[4].moon_colour, std::pow(10.0, -0.4), 1e-9);  // a magnitude fainter Sun: 2.5 times less
  for (const sky::BandParams& b : bands_from(Config())) EXPECT_DOUBLE_EQ(b.moon_colour, 1.0);
  // The V reference moves with dark_zenith_nl: against a V sky 0.4 mag brighter, a band whose own dark sky
  // stayed the same is lit 10^0.16 times more, relative to it.
  const Config bright = Config::from_text(
      fmt::format("bands:\n  r: {{sun_mag: 4.82, m_dark: {}}}\nsky_brightness: {{dark_zenith_nl: {}}}\n",
                  v_dark, 79.0 * std::pow(10.0, 0.16)),
      "bright.yaml");
  EXPECT_NEAR(bands_from(bright)[2].moon_colour, std::pow(10.0, 0.16), 1e-5);  // 1.08574 ~ 2.5 / ln 10
}

TEST(BandNamesConfig, AnotherTelescopesBandsReadWithTheirOwnPhotometry) {
  const Config c = Config::from_text(kBvri, "bvri.yaml");
  const sky::BandNames names = band_names_from(c);
  EXPECT_EQ(names.list(""), "BVRI");
  const sky::BandTable t = bands_from(c);
  const sky::BandTable lsst = bands_from(Config());
  const int B = names.index('B'), V = names.index('V'), R = names.index('R'), I = names.index('I');
  EXPECT_DOUBLE_EQ(t[B].cm, 23.0);
  EXPECT_DOUBLE_EQ(t[B].m_dark, 22.7);
  EXPECT_DOUBLE_EQ(t[R].exposure_s, 60.0);
  EXPECT_EQ(t[R].nexp, 1);
  EXPECT_DOUBLE_EQ(t[V].moon_colour, 2.0);
  // Nearest in wavelength: B (440 nm) and V (545) take g's (481) twilight, R (641) r's (622), I (798) i's
  // (756).
  EXPECT_EQ(t[B].twilight, lsst[1].twilight);
  EXPECT_EQ(t[V].twilight, lsst[1].twilight);
  EXPECT_EQ(t[R].twilight, lsst[2].twilight);
  EXPECT_EQ(t[I].twilight, lsst[3].twilight);
  // V's depth coefficients from its zero point, not LSST g's.
  EXPECT_NE(t[V].cm, lsst[1].cm);
  // The region's weights, one per band in band_names' order.
  const sky::FootprintSpec fp = footprint_from(c);
  EXPECT_DOUBLE_EQ(fp.regions[0].weights[B], 0.5);
  EXPECT_DOUBLE_EQ(fp.regions[0].weights[I], 0.25);
  EXPECT_DOUBLE_EQ(fp.regions[0].weights[4], 0.0);
  // The LSST's default filter sets hold none of these bands: every band of the telescope is loaded.
  const observatory::ObservatoryParams o = observatory_params_from(c);
  EXPECT_EQ(observatory::band_mask_text(o.bright_moon_filters, names), "BVRI");
  // The built-in programmes name only LSST bands: deep drilling and follow-ups keep none of them.
  const scheduler::SchedulerParams s = scheduler_params_from(c);
  EXPECT_TRUE(s.deep_drilling.sequence.empty());
  EXPECT_TRUE(s.too.sequences.empty());
}

TEST(BandNamesConfig, WhatIsMissingOrForeignIsRefusedByName) {
  auto error = [](const std::string& yaml) {
    try {
      const Config c = Config::from_text(yaml, "my.yaml");
      bands_from(c);
      observatory_params_from(c);
      footprint_from(c);
      scheduler_params_from(c);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  // A band of its own without its photometry.
  EXPECT_NE(error("band_names: [B]\nbands: {B: {lambda_eff_nm: 440.0, k_atm: 0.2}}\n").find("bands.B.m_dark"),
            std::string::npos);
  EXPECT_NE(error("band_names: [B]\nbands: {B: {lambda_eff_nm: 440.0, k_atm: 0.2, m_dark: 22.0}}\n")
                .find("give its cm and dcm_inf, zeropoint_mag, or throughput and band_nm"),
            std::string::npos);
  // A band the telescope does not name has no entry.
  EXPECT_NE(error("band_names: [B]\nbands: {Q: {m_dark: 22.0}}\n").find("unknown config key 'bands.Q'"),
            std::string::npos);
  // Lists the user writes name the telescope's bands.
  const std::string bvri(kBvri);
  EXPECT_NE(error(bvri + "twilight_near_sun: {bands: [r]}\n")
                .find("config key 'twilight_near_sun.bands' (my.yaml:14): unknown band 'r' (expected one of "
                      "B, V, R, I)"),
            std::string::npos)
      << error(bvri + "twilight_near_sun: {bands: [r]}\n");
  EXPECT_NE(error(bvri + "deep_drilling: {sequence: [{band: g, visits: 2}]}\n").find("unknown band 'g'"),
            std::string::npos);
  EXPECT_NE(error("band_names: [g, r, g]\n").find("'g' is given twice"), std::string::npos);
  EXPECT_NE(error("band_names: [gr]\n").find("not one letter or digit"), std::string::npos);
  // Weights: one per band where the user gives them; the built-in regions keep the LSST bands' weights and
  // cannot weigh a band of another name.
  EXPECT_EQ(error("band_names: [g, r, i]\n"), "");
  EXPECT_NE(
      error("band_names: [g, r, i]\nfootprint: {regions: [{name: WFD, dec_min_deg: -90.0, dec_max_deg: "
            "30.0, abs_gal_lat_max_deg: 90.0, abs_ecl_lat_max_deg: 90.0, weights: [1, 1, 1, 1, 1, 1]}]}\n")
          .find("expected 3 numbers, got 6"),
      std::string::npos);
  EXPECT_NE(
      error("band_names: [B, V]\nbands: {B: {cm: 23.0, dcm_inf: 0.1, lambda_eff_nm: 440.0, k_atm: 0.25, "
            "m_dark: 22.7}, V: {cm: 23.0, dcm_inf: 0.1, lambda_eff_nm: 545.0, k_atm: 0.14, m_dark: 21.8}}\n")
          .find("the built-in weights are for u g r i z y"),
      std::string::npos);
}

}  // namespace
}  // namespace fbsched::io
