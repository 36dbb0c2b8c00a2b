// "What looks wrong" on surveys built for each case (issue 28): a region part of which never rises above the
// airmass limit, a band a region's footprint weights ask for and the survey's rules never give it, and a deep
// drilling field whose sequence is too long to finish while the field is well placed. Each is a 30-night
// survey of the command-line tool, reported as a user would.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "../apps/cli_run.hpp"
#include "common/scratch.hpp"

namespace {

namespace fs = std::filesystem;
using fbsched::test::run;

// The report's "Look at" banner of a 30-night survey under the configuration text (empty: the defaults).
std::string banner_of(const std::string& name, const std::string& config) {
  const std::string dir = fbsched::test::scratch("flags_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::string global;
  if (!config.empty()) {
    std::ofstream(dir + "/config.yaml") << config;
    global = "--config " + dir + "/config.yaml ";
  }
  const auto s = run(global + "simulate --nights 30 --seed 3 --quiet --out " + dir + "/run.db");
  EXPECT_EQ(s.status, 0) << s.out;
  const auto r = run(global + "report " + dir + "/run.db --out " + dir + "/report");
  EXPECT_EQ(r.status, 0) << r.out;
  std::ifstream f(dir + "/report/index.html");
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string html = ss.str();
  const auto a = html.find("<div class=\"flags\">"), b = html.find("</div>", a);
  return a == std::string::npos ? std::string() : html.substr(a, b - a);
}

// The paper's NES reaches the north celestial pole; from Cerro Pachon (-30.2 deg) at the airmass limit 1.5
// (41.8 deg altitude) nothing north of about +18 deg ever rises high enough, whatever the survey's length.
TEST(FlagsOnDatabases, TheDefaultSurveySaysWhichPartOfNesCanNeverBeObserved) {
  const std::string banner = banner_of("default", "");
  EXPECT_NE(banner.find("of NES ("), std::string::npos) << banner;
  EXPECT_NE(banner.find("can never be observed"), std::string::npos) << banner;
  EXPECT_NE(banner.find("Dec +1"), std::string::npos) << banner;  // from about +18 deg
  EXPECT_EQ(banner.find("short of its sequences"), std::string::npos) << banner;
  EXPECT_EQ(banner.find("though its footprint weights ask for it"), std::string::npos) << banner;
}

// NES given a u weight while its rules (paper Table 4, constraint 9) forbid u there: the survey can never
// deliver what its footprint asks for, and the banner says so.
TEST(FlagsOnDatabases, ABandTheFootprintAsksForAndTheRulesForbidIsSaid) {
  const std::string banner = banner_of("nes_u", R"(footprint:
  regions:
    - {name: SCP, dec_min_deg: -90.0, dec_max_deg: -62.0, abs_gal_lat_max_deg: 90.0, abs_ecl_lat_max_deg: 90.0,
       weights: [0.161, 0.204, 0.215, 0.118, 0.120, 0.167]}
    - {name: GP, dec_min_deg: -90.0, dec_max_deg: 10.0, abs_gal_lat_max_deg: 10.0, abs_ecl_lat_max_deg: 90.0,
       weights: [0.215, 0.252, 0.221, 0.181, 0.183, 0.186]}
    - {name: WFD, dec_min_deg: -62.0, dec_max_deg: 2.0, abs_gal_lat_max_deg: 90.0, abs_ecl_lat_max_deg: 90.0,
       weights: [0.303, 0.450, 1.0, 0.701, 0.568, 0.795]}
    - {name: NES, dec_min_deg: 2.0, dec_max_deg: 90.0, abs_gal_lat_max_deg: 90.0, abs_ecl_lat_max_deg: 10.0,
       weights: [0.1, 0.117, 0.292, 0.207, 0.173, 0.0]}
)");
  EXPECT_NE(banner.find("NES has no visit in u, though its footprint weights ask for it."), std::string::npos)
      << banner;
}

// A sequence of g and y: the camera holds five filters, and y is swapped out for u around new Moon
// (observatory.dark_moon_filters), so the y step is skipped on about half the nights a sequence is begun;
// the field delivers well under the y visits its sequences ask for, and the banner says so.
TEST(FlagsOnDatabases, ADeepDrillingFieldShortOfItsSequenceIsSaid) {
  const std::string banner =
      banner_of("dd_short", "deep_drilling: {sequence: [{band: g, visits: 10}, {band: y, visits: 10}]}\n");
  EXPECT_NE(banner.find("is short of its sequences"), std::string::npos) << banner;
  EXPECT_NE(banner.find(": y "), std::string::npos) << banner;
  EXPECT_EQ(banner.find(": g "), std::string::npos) << banner;  // g is always loaded: complete
}

}  // namespace
