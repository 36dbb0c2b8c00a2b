// s1 by the paper's rule (80 percent of visited Phi1 in [0, 1]) on visits whose slews are known.
#include <gtest/gtest.h>

#include <algorithm>

#include "fbsched/train/calibrate.hpp"

namespace fbsched::train {
namespace {

std::vector<sim::VisitRow> visits_with_slews(int n, const char* program = "FBS") {
  std::vector<sim::VisitRow> v(n);
  for (int i = 0; i < n; ++i) {
    v[i].slew_s = 1.0 + i;  // 1, 2, ..., n seconds (in reverse order, to check the sort)
    v[i].program = program;
  }
  std::reverse(v.begin(), v.end());
  return v;
}

TEST(CalibrateS1, EightyPercentOfVisitedPhi1InUnitInterval) {
  const S1Calibration c = calibrate_s1(visits_with_slews(100));
  EXPECT_DOUBLE_EQ(c.quantile_s, 80.0);  // 80 of the 100 slews are <= 80 s
  EXPECT_DOUBLE_EQ(c.s1_per_min, 60.0 / 80.0);
  EXPECT_DOUBLE_EQ(c.median_s, 50.0);
  EXPECT_EQ(c.visits, 100);
  // The rule itself: with Phi1 = s1 * slew_min, exactly 80 percent of the visits have Phi1 <= 1.
  int inside = 0;
  for (const sim::VisitRow& v : visits_with_slews(100))
    inside += c.s1_per_min * v.slew_s / 60.0 <= 1.0 + 1e-12;
  EXPECT_EQ(inside, 80);
  EXPECT_DOUBLE_EQ(calibrate_s1(visits_with_slews(100), 0.5).quantile_s, 50.0);
}

TEST(CalibrateS1, DeepDrillingLeftOutAndErrors) {
  std::vector<sim::VisitRow> v = visits_with_slews(10);
  const auto dd = visits_with_slews(50, "DD");
  v.insert(v.end(), dd.begin(), dd.end());
  EXPECT_EQ(calibrate_s1(v).visits, 10);
  EXPECT_DOUBLE_EQ(calibrate_s1(v).quantile_s, 8.0);
  EXPECT_THROW(calibrate_s1(dd), std::exception);
  EXPECT_THROW(calibrate_s1(v, 1.0), std::exception);
  EXPECT_THROW(calibrate_s1(v, 0.0), std::exception);
}

}  // namespace
}  // namespace fbsched::train
