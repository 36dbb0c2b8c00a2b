// End-to-end runs of the fbsched tool: JSON contracts of ephem and sky, config dump, and one-line errors.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_run.hpp"
#include "common/scratch.hpp"

namespace {

using fbsched::test::CliRun;
using fbsched::test::run;

TEST(Cli, EphemJsonContract) {
  const CliRun r = run("ephem --mjd 2025-11-02T03:00:00 --json");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_DOUBLE_EQ(j["mjd"].get<double>(), 60981.125);
  for (const char* k : {"ra_deg", "dec_deg", "alt_deg", "az_deg"}) {
    EXPECT_TRUE(j["sun"][k].is_number()) << k;
    EXPECT_TRUE(j["moon"][k].is_number()) << k;
  }
  EXPECT_NEAR(j["moon"]["illumination"].get<double>(), 0.839, 0.005);
  EXPECT_TRUE(j["moon"]["phase_angle_deg"].is_number());
  EXPECT_TRUE(j["lst_deg"].is_number());
  for (const char* k : {"sunset_mjd", "sunrise_mjd", "evening_twilight12_mjd", "morning_twilight12_mjd",
                        "evening_twilight18_mjd", "morning_twilight18_mjd", "moonrise_mjd", "moonset_mjd"})
    EXPECT_TRUE(j["night"][k].is_number()) << k;
  EXPECT_NEAR(j["night"]["evening_twilight12_mjd"].get<double>(), 60981.001037, 1.0 / 1440);
}

TEST(Cli, SkyJsonContract) {
  const CliRun r = run("sky --mjd 60981.125 --ra 0 --dec -30 --fwhm500 0.7 --json");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* k : {"mjd", "ra_deg", "dec_deg", "alt_deg", "az_deg", "airmass", "hour_angle_h",
                        "moon_separation_deg", "cloud"})
    EXPECT_TRUE(j[k].is_number()) << k;
  for (const char* b : {"u", "g", "r", "i", "z", "y"})
    for (const char* k : {"sky_mag", "fwhm_eff_arcsec", "fwhm_geom_arcsec", "m5"})
      EXPECT_TRUE(j["bands"][b][k].is_number());
  EXPECT_NEAR(j["airmass"].get<double>(), 1.0 / std::sin(j["alt_deg"].get<double>() * M_PI / 180), 1e-6);
  // Same seed, same answer; the text form is a table.
  EXPECT_EQ(run("sky --mjd 60981.125 --ra 0 --dec -30 --json").out,
            run("sky --mjd 60981.125 --ra 0 --dec -30 --json").out);
  EXPECT_NE(run("sky --mjd 60981.125 --ra 0 --dec -30").out.find("m5"), std::string::npos);
}

TEST(Cli, ConfigDumpAndOverride) {
  const CliRun d = run("config --dump");
  ASSERT_EQ(d.status, 0);
  EXPECT_NE(d.out.find("latitude_deg: -30.244628"), std::string::npos);
  const std::string path = fbsched::test::scratch("cli.yaml");
  std::ofstream(path) << "site:\n  height_m: 100\n";
  const CliRun o = run("--config " + path + " config --dump");
  ASSERT_EQ(o.status, 0) << o.out;
  EXPECT_NE(o.out.find("height_m: 100"), std::string::npos);
}

TEST(Cli, BadInputGivesOneLineAndNonZeroExit) {
  const std::string path = fbsched::test::scratch("bad.yaml");
  std::ofstream(path) << "site:\n  latitude_deg: 95\n";
  const std::string unknown = fbsched::test::scratch("unknown.yaml");
  std::ofstream(unknown) << "site:\n  colour: blue\n";
  for (const std::string& args :
       {std::string("ephem --mjd 2025-13-45"), std::string("sky --mjd soon --ra 0 --dec 0"),
        std::string("sky --mjd 60981 --ra 0 --dec 100"), "--config " + path + " ephem",
        "--config " + unknown + " config"}) {
    const CliRun r = run(args);
    EXPECT_NE(r.status, 0) << args;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << args << ": " << r.out;
    EXPECT_EQ(r.out.rfind("fbsched: error: ", 0), 0u) << r.out;
  }
  EXPECT_NE(run("--config " + unknown + " config").out.find("site.colour"), std::string::npos);
  EXPECT_NE(run("--config /nonexistent.yaml ephem").status, 0);
}

}  // namespace

namespace {

TEST(CliMetrics, SkipBadRowsLeavesThemOutAndSaysHowMany) {
  const std::string db = fbsched::test::scratch("bad_rows.db");
  ASSERT_EQ(fbsched::test::run("simulate --nights 1 --quiet --out " + db).status, 0);
  const auto good = fbsched::test::run("metrics " + db + " --json --nside 16");
  ASSERT_EQ(good.status, 0) << good.out;
  const int visits = nlohmann::json::parse(good.out)["visits"].get<int>();
  sqlite3* h = nullptr;
  ASSERT_EQ(sqlite3_open(db.c_str(), &h), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(h,
                         "UPDATE observations SET fieldRA = NULL WHERE observationId = 3; "
                         "UPDATE observations SET band = 'x' WHERE observationId = 9",
                         nullptr, nullptr, nullptr),
            SQLITE_OK);
  sqlite3_close(h);
  EXPECT_EQ(fbsched::test::run("metrics " + db + " --nside 16").status, 1);
  const auto r = fbsched::test::run("metrics " + db + " --json --nside 16 --skip-bad-rows");
  ASSERT_EQ(r.status, 0) << r.out;
  // The warning is the first line (stderr), then the JSON.
  const std::size_t brace = r.out.find('{');
  ASSERT_NE(brace, std::string::npos) << r.out;
  EXPECT_NE(r.out.substr(0, brace).find("skipped 2 bad rows (first: "), std::string::npos) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out.substr(brace));
  EXPECT_EQ(j["visits"].get<int>(), visits - 2);
  EXPECT_EQ(j["skipped_rows"].get<int>(), 2);
}

}  // namespace
