#include <gtest/gtest.h>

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
