// The twilight near-Sun survey (issue 26) end to end: a few nights with it on, its visits checked against
// its configuration (bands, exposure, Sun altitude window, airmass, solar elongation, area, repeats and gap),
// the metrics' figures, the nights it runs on, and a resumed run equal to an uninterrupted one.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_run.hpp"
#include "common/db_rows.hpp"

namespace fbsched {
namespace {

std::vector<std::string> split(const std::string& row) {
  std::vector<std::string> out;
  std::size_t at = 0;
  for (std::size_t bar; (bar = row.find('|', at)) != std::string::npos; at = bar + 1)
    out.push_back(row.substr(at, bar - at));
  out.push_back(row.substr(at));
  return out;
}

// Each test its own directory and run (a few seconds).
class Twilight : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test::scratch("twilight");
    std::filesystem::create_directories(dir_);
    cfg_ = test::write_temp("twilight/tw.yaml", "twilight_near_sun: {enabled: true}\n");
    const auto r = test::run("--config " + cfg_ + " simulate --nights 4 --quiet --out " + db());
    ASSERT_EQ(r.status, 0) << r.out;
  }
  std::string db() const { return dir_ + "/tw.db"; }
  std::string dir_, cfg_;
};

TEST_F(Twilight, VisitsFollowTheirConfiguration) {
  const auto rows =
      test::rows(db(),
                 "SELECT band, visitExposureTime, numExposures, visitTime, sunAlt, sunAz, airmass, "
                 "solarElong, fieldDec, "
                 "scheduler_note FROM observations WHERE observation_reason = 'twilight_near_sun'");
  ASSERT_GE(rows.size(), 100u);  // about 15 fields x 4 visits every morning
  for (const std::string& row : rows) {
    const auto c = split(row);
    EXPECT_TRUE(c[0] == "r" || c[0] == "i" || c[0] == "z") << row;
    EXPECT_DOUBLE_EQ(std::stod(c[1]), 15.0) << row;
    EXPECT_EQ(c[2], "1") << row;
    EXPECT_DOUBLE_EQ(std::stod(c[3]), 16.0) << row;  // one 15 s exposure and the 1 s shutter
    // Bright twilight: the Sun above -14.8 deg, or the morning's last 25 min (Sun in the east, below -12).
    const double sun_alt = std::stod(c[4]), sun_az = std::stod(c[5]);
    EXPECT_LT(sun_alt, -11.9) << row;
    EXPECT_TRUE(sun_alt > -14.8 || (sun_az < 180.0 && sun_alt > -18.0)) << row;
    // The limits hold at the cell's centre when chosen; the pointing's dither (0.7 deg) and the slew's time
    // move them a little.
    EXPECT_LE(std::stod(c[6]), 2.1) << row;
    EXPECT_LE(std::stod(c[7]), 61.0) << row;
    EXPECT_LT(std::stod(c[8]), 31.0) << row;
    EXPECT_EQ(c[9], "twilight_near_sun") << row;
  }
}

TEST_F(Twilight, EachFieldRepeatsAtMostFourTimesAtLeastFiveMinutesApart) {
  // A field's pointing is the same all night (the dither is per night and cell).
  const auto rows = test::rows(db(),
                               "SELECT night, fieldRA, fieldDec, observationStartMJD FROM observations WHERE "
                               "observation_reason = 'twilight_near_sun' ORDER BY observationStartMJD");
  std::map<std::string, std::vector<double>> by_field;
  for (const std::string& row : rows) {
    const auto c = split(row);
    by_field[c[0] + "|" + c[1] + "|" + c[2]].push_back(std::stod(c[3]));
  }
  ASSERT_GE(by_field.size(), 20u);
  int complete = 0;
  for (const auto& [field, mjds] : by_field) {
    EXPECT_LE(mjds.size(), 4u) << field;
    complete += mjds.size() == 4u;
    for (std::size_t k = 1; k < mjds.size(); ++k) EXPECT_GE((mjds[k] - mjds[k - 1]) * 1440.0, 4.99) << field;
  }
  EXPECT_GE(complete, static_cast<int>(by_field.size()) * 3 / 4);
}

TEST_F(Twilight, MetricsCountTheVisitsAndDescribeThem) {
  const auto m = test::run("--config " + cfg_ + " metrics --json " + db());
  ASSERT_EQ(m.status, 0) << m.out;
  const nlohmann::json j = nlohmann::json::parse(m.out)["twilight_near_sun"];
  const long n = std::stol(test::rows(
      db(), "SELECT count(*) FROM observations WHERE observation_reason = 'twilight_near_sun'")[0]);
  EXPECT_EQ(j["visits"].get<long>(), n);
  EXPECT_NEAR(j["visits_per_year"].get<double>(), n * 365.25 / 4, 1e-6);
  EXPECT_GT(j["solar_elongation_median_deg"].get<double>(), 20.0);
  EXPECT_LE(j["solar_elongation_p90_deg"].get<double>(), 61.0);
  EXPECT_GE(j["airmass_median"].get<double>(), 1.0);
  EXPECT_LE(j["airmass_p90"].get<double>(), 2.1);
  // A survey without it has no such figures.
  const std::string plain = dir_ + "/plain.db";
  ASSERT_EQ(test::run("simulate --nights 1 --quiet --out " + plain).status, 0);
  const auto p = test::run("metrics --json " + plain);
  ASSERT_EQ(p.status, 0) << p.out;
  EXPECT_FALSE(nlohmann::json::parse(p.out).contains("twilight_near_sun"));
}

// Explain says a twilight visit was chosen by the survey's own rule, not the policy's argmin.
TEST_F(Twilight, ExplainNamesTheInterruption) {
  const std::string id = test::rows(
      db(),
      "SELECT observationId FROM observations WHERE observation_reason = 'twilight_near_sun' LIMIT 1")[0];
  const auto e = test::run("--config " + cfg_ + " explain " + db() + " --visit " + id);
  ASSERT_EQ(e.status, 0) << e.out;
  EXPECT_NE(e.out.find("(twilight_near_sun)"), std::string::npos) << e.out;
  EXPECT_NE(e.out.find("the twilight near-Sun survey (an interruption"), std::string::npos) << e.out;
}

TEST_F(Twilight, RunsOnlyOnItsNightsAndResumesExactly) {
  const std::string every2 =
      test::write_temp("twilight/every2.yaml", "twilight_near_sun: {enabled: true, night_every: 2}\n");
  const std::string a = dir_ + "/a.db", b = dir_ + "/b.db";
  ASSERT_EQ(test::run("--config " + every2 + " simulate --nights 4 --quiet --out " + a).status, 0);
  for (const std::string& night : test::rows(
           a, "SELECT DISTINCT night FROM observations WHERE observation_reason = 'twilight_near_sun'"))
    EXPECT_EQ(std::stoi(night) % 2, 0) << night;
  ASSERT_EQ(test::run("--config " + every2 + " simulate --nights 2 --quiet --out " + b).status, 0);
  ASSERT_EQ(test::run("--config " + every2 + " simulate --nights 4 --quiet --resume --out " + b).status, 0);
  const std::string q = "SELECT * FROM observations ORDER BY observationId";
  EXPECT_EQ(test::rows(a, q), test::rows(b, q));
}

}  // namespace
}  // namespace fbsched
