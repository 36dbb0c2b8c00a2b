// The report's summary flags (issue 17): what looks wrong is said in words.
#include <gtest/gtest.h>

#include "fbsched/report/flags.hpp"

using fbsched::report::survey_flags;
using nlohmann::json;

namespace {

// A survey that looks right: every band observed, every region-band cell of the paper's Table 6 too.
json good() {
  json m = {{"visits", 1000}, {"open_shutter_fraction", 0.71}, {"median_airmass", 1.12}};
  for (const char* b : {"u", "g", "r", "i", "z", "y"}) m["bands"][b] = {{"visits", 100}};
  for (const char* r : {"WFD", "NES", "SCP", "GP"})
    for (const char* b : {"u", "g", "r", "i", "z", "y"}) m["regions"][r][b] = {{"coadd_median", 25.0}};
  m["regions"]["WFD"]["pair_fraction_median"] = 0.5;
  return m;
}

bool has(const std::vector<std::string>& flags, const std::string& text) {
  for (const auto& f : flags)
    if (f.find(text) != std::string::npos) return true;
  return false;
}

}  // namespace

TEST(Flags, AGoodSurveyHasNone) {
  EXPECT_TRUE(survey_flags(good(), 365, 0).empty());
}

TEST(Flags, MissingBandsRegionsAndPoorFiguresAreSaid) {
  json m = good();
  m["bands"]["u"]["visits"] = 0;
  m["regions"]["NES"]["g"]["coadd_median"] = nullptr;  // the paper observes NES in g
  m["regions"]["NES"]["u"]["coadd_median"] = nullptr;  // ... but not in u: no flag
  m["open_shutter_fraction"] = 0.45;
  m["median_airmass"] = 1.4;
  m["regions"]["WFD"]["pair_fraction_median"] = 0.1;
  const auto f = survey_flags(m, 365, 12);
  EXPECT_TRUE(has(f, "No visit in u."));
  EXPECT_TRUE(has(f, "NES has no visit in g"));
  EXPECT_FALSE(has(f, "NES has no visit in u"));
  EXPECT_TRUE(has(f, "open-shutter fraction is 0.450"));
  EXPECT_TRUE(has(f, "median airmass is 1.400"));
  EXPECT_TRUE(has(f, "Only 0.10 of WFD"));
  EXPECT_TRUE(has(f, "12 rows"));
  EXPECT_EQ(f.size(), 6u);
  EXPECT_EQ(survey_flags(json{{"visits", 0}}, 10, 0), std::vector<std::string>{"The survey has no visits."});
}

// Issue 28: a ten-year survey that never visits part of a region (NES north of about +18 deg never rises
// above the airmass limit), or whose deep drilling fields miss bands, does not read "nothing looks wrong".
TEST(Flags, UnvisitedFootprintAndDeepDrillingGapsAreSaid) {
  json m = good();
  m["regions"]["NES"]["cells"] = 200;
  m["regions"]["NES"]["cells_visited"] = 150;
  m["regions"]["WFD"]["cells"] = 1000;
  m["regions"]["WFD"]["cells_visited"] = 995;  // a few edge cells: no flag
  m["dd_visits"]["COSMOS"] = {{"u", 0}, {"g", 5}, {"r", 5}, {"i", 5}, {"z", 5}, {"y", 0}, {"total", 20}};
  m["dd_visits"]["XMM_LSS"] = {{"u", 1}, {"g", 5}, {"r", 5}, {"i", 5}, {"z", 5}, {"y", 1}, {"total", 22}};
  const auto f = survey_flags(m, 3650, 0);
  EXPECT_TRUE(has(f, "25% of NES (50 of 200 cells) was never visited.")) << f.size();
  EXPECT_FALSE(has(f, "of WFD"));
  EXPECT_TRUE(has(f, "Deep drilling field COSMOS has no visit in u, y."));
  EXPECT_FALSE(has(f, "XMM_LSS"));
  EXPECT_EQ(f.size(), 2u);
  // A short survey has not yet had the chance: no such flags.
  EXPECT_TRUE(survey_flags(m, 30, 0).empty());
}
