// The report's summary flags (issues 17 and 28): what looks wrong is said in words, judged against the
// survey's own configuration (its footprint weights, its airmass limit, its deep drilling sequences).
#include <gtest/gtest.h>

#include "fbsched/report/flags.hpp"

using fbsched::report::survey_flags;
using nlohmann::json;

namespace {

// A survey that looks right: every band observed, every region-band its footprint weights ask for too (NES
// has no weight in u or y, as in the paper's Table 4).
json good() {
  json m = {{"visits", 1000}, {"open_shutter_fraction", 0.71}, {"median_airmass", 1.12}};
  for (const char* b : {"u", "g", "r", "i", "z", "y"}) m["bands"][b] = {{"visits", 100}};
  for (const char* r : {"WFD", "NES", "SCP", "GP"})
    for (const char* b : {"u", "g", "r", "i", "z", "y"}) {
      const bool nes_uy = std::string(r) == "NES" && (std::string(b) == "u" || std::string(b) == "y");
      m["regions"][r][b] = {
          {"coadd_median", 25.0}, {"cells_visited", nes_uy ? 0 : 100}, {"target_weight", nes_uy ? 0.0 : 0.3}};
    }
  m["regions"]["WFD"]["pair_fraction_median"] = 0.5;
  return m;
}

bool has(const std::vector<std::string>& flags, const std::string& text) {
  for (const auto& f : flags)
    if (f.find(text) != std::string::npos) return true;
  return false;
}

std::string all(const std::vector<std::string>& flags) {
  std::string s;
  for (const auto& f : flags) s += f + "\n";
  return s;
}

}  // namespace

TEST(Flags, AGoodSurveyHasNone) {
  EXPECT_TRUE(survey_flags(good(), 365, 0).empty()) << all(survey_flags(good(), 365, 0));
}

TEST(Flags, MissingBandsRegionsAndPoorFiguresAreSaid) {
  json m = good();
  m["bands"]["u"]["visits"] = 0;
  m["regions"]["NES"]["g"]["cells_visited"] = 0;  // NES's weights ask for g
  m["open_shutter_fraction"] = 0.45;
  m["median_airmass"] = 1.4;
  m["regions"]["WFD"]["pair_fraction_median"] = 0.1;
  const auto f = survey_flags(m, 365, 12);
  EXPECT_TRUE(has(f, "No visit in u."));
  EXPECT_TRUE(has(f, "NES has no visit in g, though its footprint weights ask for it.")) << all(f);
  EXPECT_FALSE(has(f, "NES has no visit in u"));  // ... but not for u (weight 0): no flag
  EXPECT_TRUE(has(f, "open-shutter fraction is 0.450"));
  EXPECT_TRUE(has(f, "median airmass is 1.400"));
  EXPECT_TRUE(has(f, "Only 0.10 of WFD"));
  EXPECT_TRUE(has(f, "12 rows"));
  EXPECT_EQ(f.size(), 6u) << all(f);
  EXPECT_EQ(survey_flags(json{{"visits", 0}}, 10, 0), std::vector<std::string>{"The survey has no visits."});
  // A band missing after a week is not yet a flag: u and y come in their own time of the month.
  EXPECT_FALSE(has(survey_flags(m, 7, 0), "NES has no visit in g"));
}

// Issue 28: a ten-year survey that never visits part of a region, or whose deep drilling fields miss bands,
// does not read "nothing looks wrong".
TEST(Flags, UnvisitedFootprintAndDeepDrillingGapsAreSaid) {
  json m = good();
  m["regions"]["NES"]["cells"] = 200;
  m["regions"]["NES"]["cells_visited"] = 150;
  m["regions"]["WFD"]["cells"] = 1000;
  m["regions"]["WFD"]["cells_visited"] = 995;  // a few edge cells: no flag
  m["dd_visits"]["COSMOS"] = {{"u", 0}, {"g", 5}, {"r", 5}, {"i", 5}, {"z", 5}, {"y", 0}, {"total", 20}};
  m["dd_visits"]["XMM_LSS"] = {{"u", 1}, {"g", 5}, {"r", 5}, {"i", 5}, {"z", 5}, {"y", 1}, {"total", 22}};
  const auto f = survey_flags(m, 3650, 0);
  EXPECT_TRUE(has(f, "25% of the observable part of NES (50 of 200 cells) was never visited.")) << all(f);
  EXPECT_FALSE(has(f, "of WFD"));
  EXPECT_TRUE(has(f, "Deep drilling field COSMOS has no visit in u, y."));
  EXPECT_FALSE(has(f, "XMM_LSS"));
  EXPECT_EQ(f.size(), 2u) << all(f);
  // A short survey has not yet had the chance: no such flags.
  EXPECT_TRUE(survey_flags(m, 30, 0).empty()) << all(survey_flags(m, 30, 0));
}

// Cells that never rise above the airmass limit are said as such at any length, and are not counted again
// as "never visited".
TEST(Flags, CellsThatCanNeverBeObservedAreSaidApart) {
  json m = good();
  m["regions"]["NES"]["cells"] = 200;
  m["regions"]["NES"]["cells_never_observable"] = 40;
  m["regions"]["NES"]["never_observable_dec_deg"] = {18.2, 39.6};
  m["regions"]["NES"]["cells_visited"] = 150;  // of the 160 observable: 94 percent, no second flag
  for (int nights : {20, 3650}) {
    const auto f = survey_flags(m, nights, 0);
    EXPECT_TRUE(has(f, "20% of NES (40 of 200 cells, Dec +18 to +40 deg) can never be observed")) << all(f);
    EXPECT_FALSE(has(f, "never visited")) << all(f);
  }
}

// A deep drilling field whose sequences are begun and cut short (the field sets, the night ends) is short of
// them; one that delivers what its sequences ask for is not; a band outside its sequences is not asked for.
TEST(Flags, DeepDrillingShortOfItsSequencesIsSaid) {
  json m = good();
  m["dd_visits"]["COSMOS"] = {{"u", 0},  {"g", 40}, {"r", 100},    {"i", 40},
                              {"z", 40}, {"y", 0},  {"total", 220}};
  for (const char* b : {"u", "g", "r", "i", "z", "y"})
    m["dd_sequences"]["COSMOS"][b] = {
        {"nights", std::string(b) == "u" || std::string(b) == "y" ? 0 : 10},
        {"visits_per_sequence", std::string(b) == "u" || std::string(b) == "y" ? 0 : 4}};
  m["dd_sequences"]["COSMOS"]["r"]["visits_per_sequence"] = 20;  // 100 of 200
  const auto f = survey_flags(m, 3650, 0);
  EXPECT_TRUE(has(f,
                  "Deep drilling field COSMOS is short of its sequences: visits taken of those its sequences "
                  "begun ask for: r 100 of 200 (50%)."))
      << all(f);
  // Bands outside its sequences are said apart, as the configuration's choice.
  EXPECT_TRUE(
      has(f,
          "Deep drilling field COSMOS has no deep drilling visit in u, y: its sequences (deep_drilling) "
          "take none."))
      << all(f);
  EXPECT_EQ(f.size(), 2u) << all(f);
}
