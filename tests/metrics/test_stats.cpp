// The metrics' order statistics against a plain sort-based reference on random inputs: the selection median
// and the median from counts per value give distribution()'s median exactly.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "fbsched/metrics/stats.hpp"

namespace fbsched::metrics {
namespace {

TEST(Stats, SelectionMedianIsTheSortedMedian) {
  std::mt19937_64 rng(5);
  for (int trial = 0; trial < 400; ++trial) {
    const int n = 1 + static_cast<int>(rng() % 300);
    std::vector<double> v(n);
    for (double& x : v) x = std::normal_distribution<double>(0.0, 3.0)(rng);
    if (trial % 4 == 0)  // ties
      for (double& x : v) x = std::round(x);
    std::vector<double> with_nan = v;
    with_nan.push_back(NAN);
    with_nan.push_back(INFINITY);
    EXPECT_EQ(median_of(with_nan), distribution(v).median) << "trial " << trial;
  }
  EXPECT_TRUE(std::isnan(median_of({})));
  EXPECT_TRUE(std::isnan(median_of({NAN})));
  EXPECT_EQ(median_of({1.0, 4.0}), 2.5);
}

TEST(Stats, MedianFromCountsIsTheMedianOfTheValues) {
  std::mt19937_64 rng(6);
  for (int trial = 0; trial < 400; ++trial) {
    std::vector<std::int64_t> counts(1 + rng() % 40, 0), below(trial % 3 == 0 ? 1 + rng() % 10 : 0, 0);
    std::vector<double> values;
    const int n = static_cast<int>(rng() % 200);
    for (int k = 0; k < n; ++k) {
      if (!below.empty() && rng() % 5 == 0) {
        const std::size_t g = 1 + rng() % (below.size() - (below.size() > 1 ? 1 : 0));
        if (g < below.size()) {
          ++below[g];
          values.push_back(-static_cast<double>(g));
          continue;
        }
      }
      const std::size_t g = rng() % counts.size();
      ++counts[g];
      values.push_back(static_cast<double>(g));
    }
    if (values.empty()) {
      EXPECT_TRUE(std::isnan(median_of_counts(counts, below)));
      continue;
    }
    EXPECT_EQ(median_of_counts(counts, below), median_of(values)) << "trial " << trial;
  }
  EXPECT_EQ(median_of_counts({0, 2, 0, 1}), 1.0);     // 1 1 3
  EXPECT_EQ(median_of_counts({0, 1, 0, 1}), 2.0);     // 1 3
  EXPECT_EQ(median_of_counts({1}, {0, 0, 1}), -1.0);  // -2 0
}

}  // namespace
}  // namespace fbsched::metrics
