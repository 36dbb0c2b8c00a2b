// `fbsched metrics --paper` (the paper's Tables 5 and 6 beside a survey's, text and JSON) and `fbsched train
// s1` (the paper's rule for Phi1's scale) end to end on a two-night survey.
#include <gtest/gtest.h>
#include <stdlib.h>
#include <unistd.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "cli_run.hpp"

namespace {

using fbsched::test::run;

class CliPaper : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // One database for the suite, in a fresh directory of its own (removed after the suite).
    std::string pattern = std::string(::testing::TempDir()) + "fbsched_paper_XXXXXX";
    ASSERT_NE(mkdtemp(pattern.data()), nullptr);
    dir_ = pattern;
    db_ = (dir_ / "two.db").string();
    const auto r = run("simulate --nights 2 --quiet --out " + db_);
    ASSERT_EQ(r.status, 0) << r.out;
  }
  static void TearDownTestSuite() { std::filesystem::remove_all(dir_); }
  static std::filesystem::path dir_;
  static std::string db_;
};
std::filesystem::path CliPaper::dir_;
std::string CliPaper::db_;

TEST_F(CliPaper, JsonHasThePapersTablesBesideOurs) {
  const auto r = run("metrics " + db_ + " --paper --json --nside 32");
  ASSERT_EQ(r.status, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j.contains("paper"));
  const nlohmann::json& p = j["paper"];
  EXPECT_NE(p["source"].get<std::string>().find("Naghib"), std::string::npos);
  EXPECT_EQ(p["table6_cells"].get<int>(), 22);  // WFD, GP, SCP 6 bands each, NES g r i z
  EXPECT_DOUBLE_EQ(p["table6"]["WFD"]["r"]["paper_median"].get<double>(), 27.14);
  EXPECT_DOUBLE_EQ(p["table6"]["SCP"]["y"]["paper_median"].get<double>(), 23.88);
  EXPECT_FALSE(p["table6"]["NES"].contains("u"));
  const double ours = j["regions"]["WFD"]["r"]["coadd_median"].get<double>();
  EXPECT_NEAR(p["table6"]["WFD"]["r"]["difference"].get<double>(), ours - 27.14, 1e-12);
  // Two nights are ~2.5 mag short of ten years everywhere.
  EXPECT_EQ(p["table6_short"].get<int>(), 22);
  EXPECT_DOUBLE_EQ(p["table5"]["open_shutter_fraction"]["paper"].get<double>(), 0.705);
  EXPECT_NEAR(p["table5"]["open_shutter_fraction"]["difference"].get<double>(),
              j["open_shutter_fraction"].get<double>() - 0.705, 1e-12);
  // Without --paper, no paper key.
  const auto plain = run("metrics " + db_ + " --json --nside 32");
  EXPECT_FALSE(nlohmann::json::parse(plain.out).contains("paper"));
}

TEST_F(CliPaper, TextTableNamesTheShortCells) {
  const auto r = run("metrics " + db_ + " --paper --nside 32");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("Beside the paper"), std::string::npos);
  EXPECT_NE(r.out.find("22 of 22 region-band cells more than 0.10 mag shallower"), std::string::npos);
  EXPECT_NE(r.out.find("WFD r"), std::string::npos);
}

TEST_F(CliPaper, S1ByThePapersRule) {
  const auto r = run("train s1 " + db_);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("80th percentile"), std::string::npos);
  EXPECT_NE(r.out.find("slew_scale_per_min:"), std::string::npos);
  const auto missing = run("train s1 " + (dir_ / "none.db").string());
  EXPECT_NE(missing.status, 0);
  EXPECT_NE(missing.out.find("no such database"), std::string::npos);
}

}  // namespace
