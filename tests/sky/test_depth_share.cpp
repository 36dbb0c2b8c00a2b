// Phi4's ranking of the depths (sky/depth_share): against a count of the deeper values done here, and its
// independence of the weather, which lets one ranking per sky snapshot serve every weather realisation.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <vector>

#include "fbsched/io/model_config.hpp"
#include "fbsched/sky/conditions.hpp"
#include "fbsched/sky/depth_share.hpp"

namespace fbsched::sky {
namespace {

// Values far enough apart to fall in bins of their own: the share is the count of larger values over the
// count of finite ones, exactly; the entries of non-finite values are left alone.
TEST(DepthRanker, SharesAreTheFractionOfFiniteValuesDeeper) {
  std::mt19937_64 g(5);
  const int m = 500;
  std::vector<float> v(m);
  for (int i = 0; i < m; ++i) v[i] = 22.0f + 0.01f * static_cast<float>(i);  // 4.99 mag over 4096 bins
  std::shuffle(v.begin(), v.end(), g);
  v[17] = std::numeric_limits<float>::quiet_NaN();
  v[230] = -std::numeric_limits<float>::infinity();
  std::vector<float> out(m, 7.0f);
  DepthRanker ranker;
  ranker.rank(v, out.data());
  const int finite = m - 2;
  for (int i = 0; i < m; ++i) {
    if (!std::isfinite(v[i])) {
      EXPECT_EQ(out[i], 7.0f) << i;
      continue;
    }
    int deeper = 0;
    for (int j = 0; j < m; ++j) deeper += std::isfinite(v[j]) && v[j] > v[i];
    EXPECT_FLOAT_EQ(out[i], static_cast<float>(deeper) / finite) << i;
  }
  // The deepest is 0.
  EXPECT_EQ(*std::min_element(out.begin(), out.end()), 0.0f);
}

TEST(DepthRanker, ValuesInOneBinCountAsEqualAndNothingFiniteRanksNothing) {
  DepthRanker ranker;
  const std::vector<float> v = {24.0f, 24.00001f, 26.0f, 25.0f};  // bins of 2 mag / 4096
  std::vector<float> row(4, -1.0f);
  ranker.rank(v, row.data());
  EXPECT_FLOAT_EQ(row[0], 0.5f);  // 26 and 25 deeper; 24.00001 in its bin
  EXPECT_FLOAT_EQ(row[1], 0.5f);
  EXPECT_FLOAT_EQ(row[2], 0.0f);
  EXPECT_FLOAT_EQ(row[3], 0.25f);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const std::vector<float> none = {nan, nan, -std::numeric_limits<float>::infinity(), nan};
  std::vector<float> untouched(4, 3.0f);
  ranker.rank(none, untouched.data());
  EXPECT_EQ(untouched, std::vector<float>(4, 3.0f));
  // One finite value: nothing deeper.
  const std::vector<float> one = {nan, 24.0f, nan, nan};
  ranker.rank(one, untouched.data());
  EXPECT_EQ(untouched[1], 0.0f);
}

// m5 is the band's constant of the seeing and clouds plus the cell's own part, so the same sky under any
// weather has one ranking; and that ranking is the one of the conditions' own m5 (the scheduler's, without
// a sky snapshot) but for values at a bin's edge, which the weather's constant can move across it.
TEST(Conditions, TheDepthRankingIsTheSameUnderAnyWeather) {
  const io::Config config;
  const SkyGrid grid = SkyGrid::healpix(32);
  const ConditionsModel model(grid, io::conditions_params_from(config));
  const int n = grid.size();
  const float limit = 1.5f;
  int compared = 0, equal = 0;
  for (double mjd : {60981.05, 60990.2, 61100.3}) {
    Conditions good, poor;
    model.compute(mjd, 0.55, 0.0, good, limit);
    model.compute(mjd, 1.4, 0.6, poor, limit);
    ASSERT_TRUE(good.depth_share && poor.depth_share);
    EXPECT_EQ(good.depth_share->airmass_limit, limit);
    EXPECT_EQ(good.depth_share->deeper, poor.depth_share->deeper) << mjd;
    // The same sky snapshot under two weathers shares one table.
    SkySnapshot sky;
    model.compute_sky(mjd, sky, limit);
    Conditions a, b;
    model.apply_weather(sky, 0.55, 0.0, a);
    model.apply_weather(sky, 1.4, 0.6, b);
    EXPECT_EQ(a.depth_share.get(), b.depth_share.get());
    EXPECT_EQ(a.depth_share->deeper, good.depth_share->deeper);
    // The ranked cells are those at or below the limit.
    std::vector<int> visible;
    for (int c = 0; c < n; ++c)
      if (poor.airmass[c] <= limit) visible.push_back(c);
    ASSERT_GT(visible.size(), 500u);
    EXPECT_EQ(poor.depth_share->ranked, visible);
    ASSERT_EQ(poor.depth_share->deeper.size(), visible.size() * kNumBands);
    DepthRanker ranker;
    for (int band = 0; band < kNumBands; ++band) {
      EXPECT_GT(good.m5[band][visible[0]], poor.m5[band][visible[0]] + 0.5f);  // the weather matters to m5
      std::vector<float> m5(visible.size());
      for (std::size_t i = 0; i < visible.size(); ++i) m5[i] = poor.m5[band][visible[i]];
      std::vector<float> own(visible.size(), 1.0f);
      ranker.rank(m5, own.data());
      const float* shared = poor.depth_share->deeper.data() + band * visible.size();
      // A cell's two shares differ by at most the cells within two bins of its depth (bin edges, and the
      // range they divide, move by rounding with the weather's constant).
      const auto [lo, hi] = std::minmax_element(m5.begin(), m5.end());
      const float width = (*hi - *lo) / DepthRanker::kBins;
      for (std::size_t i = 0; i < visible.size(); ++i) {
        ++compared;
        equal += shared[i] == own[i];
        int near = 0;
        for (float x : m5) near += std::fabs(x - m5[i]) <= 2.0f * width;
        EXPECT_LE(std::fabs(shared[i] - own[i]), (near + 0.5) / visible.size()) << band << " " << i;
      }
    }
  }
  EXPECT_GT(equal, 0.98 * compared);
  RecordProperty("equal_shares", fmt::format("{} of {}", equal, compared));
}

}  // namespace
}  // namespace fbsched::sky
