// Ensemble statistics (issue 16) against values computed independently (scipy.stats.t.ppf, by hand) and,
// on synthetic normal data with a known mean, the intervals' coverage.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <cstdio>
#include <random>

#include "fbsched/ensemble/figures.hpp"
#include "fbsched/ensemble/stats.hpp"
#include "fbsched/util/error.hpp"

using namespace fbsched::ensemble;

TEST(EnsembleStats, StudentTQuantilesMatchTables) {
  // scipy.stats.t.ppf(0.975, dof)
  EXPECT_NEAR(student_t_quantile(0.975, 1), 12.706204736174698, 1e-9);
  EXPECT_NEAR(student_t_quantile(0.975, 4), 2.7764451051977987, 1e-12);
  EXPECT_NEAR(student_t_quantile(0.975, 15), 2.1314495455597742, 1e-12);
  EXPECT_NEAR(student_t_quantile(0.975, 1000), 1.9623390808264078, 1e-12);
  EXPECT_THROW(student_t_quantile(1.0, 3), fbsched::Error);
  EXPECT_THROW(student_t_quantile(0.5, 0), fbsched::Error);
}

TEST(EnsembleStats, MeanStdAndIntervalOfAKnownSample) {
  const Estimate e = estimate({1, 2, 3, 4, 5});
  EXPECT_EQ(e.n, 5);
  EXPECT_DOUBLE_EQ(e.mean, 3.0);
  EXPECT_NEAR(e.std, std::sqrt(2.5), 1e-15);
  const double half = 2.7764451051977987 * std::sqrt(2.5) / std::sqrt(5.0);
  EXPECT_NEAR(e.lo, 3.0 - half, 1e-12);
  EXPECT_NEAR(e.hi, 3.0 + half, 1e-12);
  // NaN values are left out; one value has no spread or interval; equal values a zero-width interval.
  const Estimate f = estimate({2.0, std::nan(""), 4.0});
  EXPECT_EQ(f.n, 2);
  EXPECT_DOUBLE_EQ(f.mean, 3.0);
  EXPECT_TRUE(std::isnan(estimate({7.0}).std));
  const Estimate g = estimate({0.25, 0.25, 0.25});
  EXPECT_EQ(g.lo, 0.25);
  EXPECT_EQ(g.hi, 0.25);
  EXPECT_EQ(estimate({}).n, 0);
}

// Coverage: over many synthetic ensembles drawn from N(5, 2), the 95 percent interval holds the true mean
// about 95 percent of the time (binomial sd over 4000 trials: 0.34 percent).
TEST(EnsembleStats, IntervalsCoverTheTrueMean) {
  std::mt19937_64 rng(2024);
  std::normal_distribution<double> normal(5.0, 2.0);
  for (const auto& [method, n, lo, hi] :
       {std::tuple{CiMethod::student_t, 4, 0.935, 0.965}, std::tuple{CiMethod::student_t, 16, 0.935, 0.965},
        std::tuple{CiMethod::bootstrap, 40, 0.925, 0.965}}) {
    StatsOptions o;
    o.method = method;
    o.resamples = 1000;
    int covered = 0;
    const int trials = method == CiMethod::bootstrap ? 1000 : 4000;
    for (int t = 0; t < trials; ++t) {
      std::vector<double> x(static_cast<std::size_t>(n));
      for (double& v : x) v = normal(rng);
      o.seed = static_cast<std::uint64_t>(t);
      const Estimate e = estimate(x, o);
      covered += e.lo <= 5.0 && 5.0 <= e.hi;
    }
    const double c = static_cast<double>(covered) / trials;
    EXPECT_GT(c, lo) << ci_method_name(method) << " n=" << n;
    EXPECT_LT(c, hi) << ci_method_name(method) << " n=" << n;
  }
}

TEST(EnsembleStats, BootstrapIsSeededAndNearStudentForLargeSamples) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<double> x(200);
  for (double& v : x) v = normal(rng);
  StatsOptions b;
  b.method = CiMethod::bootstrap;
  const Estimate e1 = estimate(x, b), e2 = estimate(x, b), t = estimate(x);
  EXPECT_EQ(e1.lo, e2.lo);
  EXPECT_EQ(e1.hi, e2.hi);
  EXPECT_NEAR(e1.hi - e1.lo, t.hi - t.lo, 0.1 * (t.hi - t.lo));
}

TEST(EnsembleStats, PairedDifferences) {
  const std::vector<double> a = {1.0, 2.0, 3.0, 4.0};
  const PairedEstimate same = paired(a, a);
  EXPECT_EQ(same.diff.mean, 0.0);
  EXPECT_EQ(same.diff.lo, 0.0);
  EXPECT_EQ(same.diff.hi, 0.0);
  EXPECT_FALSE(same.significant);
  // A shift far smaller than the spread across seeds, but the same under every seed: pairing sees it.
  const std::vector<double> b = {1.01, 2.012, 3.009, 4.011};
  const PairedEstimate up = paired(a, b);
  EXPECT_TRUE(up.significant);
  EXPECT_GT(up.diff.lo, 0.0);
  EXPECT_NEAR(up.diff.mean, 0.0105, 1e-12);
  const PairedEstimate down = paired(b, a);
  EXPECT_TRUE(down.significant);
  EXPECT_LT(down.diff.hi, 0.0);
  // Noise around zero is not flagged.
  EXPECT_FALSE(paired(a, {1.1, 1.9, 3.05, 3.95}).significant);
  EXPECT_THROW(paired(a, {1.0}), fbsched::Error);
}

TEST(EnsembleFigures, FlattenSummarizeAndCsv) {
  const nlohmann::json m = {
      {"visits", 10},
      {"open_shutter_fraction", 0.7},
      {"regions", {{"WFD", {{"r", {{"coadd_median", 27.0}, {"coadd_variance", nullptr}}}}}}},
      {"same_night_revisit_gaps", {{{"from_min", 1}, {"count", 2}}}}};
  const Figures f = flatten_figures(m);
  EXPECT_EQ(f.size(), 4u);
  EXPECT_EQ(f.at("regions.WFD.r.coadd_median"), 27.0);
  EXPECT_TRUE(std::isnan(f.at("regions.WFD.r.coadd_variance")));
  EXPECT_EQ(f.count("same_night_revisit_gaps"), 0u);
  std::vector<Realisation> rs;
  for (std::uint64_t s : {3u, 1u, 2u}) {
    Realisation r;
    r.label = "A";
    r.seed = s;
    r.figures = {{"x", static_cast<double>(s)}, {"y", 1.0}};
    rs.push_back(r);
    r.label = "B";
    r.figures = {{"x", static_cast<double>(s) + 0.5}, {"y", 1.0}};
    rs.push_back(r);
  }
  const auto s = summarize({{"A", "", "h1"}, {"B", "b.yaml", "h2"}}, {1, 2, 3}, rs, {});
  EXPECT_EQ(s["realisations"], 3);
  EXPECT_DOUBLE_EQ(s["figures"]["x"]["mean"].get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(s["figures"]["x"]["std"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(s["compare"]["x"]["diff_mean"].get<double>(), 0.5);
  EXPECT_TRUE(s["compare"]["x"]["significant"].get<bool>());
  EXPECT_FALSE(s["compare"]["y"]["significant"].get<bool>());
  EXPECT_EQ(s["compare"]["y"]["diff_mean"].get<double>(), 0.0);
  // The order of the records does not matter.
  std::vector<Realisation> reversed(rs.rbegin(), rs.rend());
  EXPECT_EQ(summarize({{"A", "", "h1"}, {"B", "b.yaml", "h2"}}, {1, 2, 3}, reversed, {}).dump(), s.dump());
  EXPECT_EQ(realisations_csv(rs),
            "configuration,seed,x,y\nA,1,1,1\nA,2,2,1\nA,3,3,1\nB,1,1.5,1\nB,2,2.5,1\nB,3,3.5,1\n");
  // A seed without a record is an error, not a silently smaller ensemble.
  EXPECT_THROW(summarize({{"A", "", "h1"}}, {1, 2, 4}, rs, {}), fbsched::Error);
}

// Coverage on synthetic data (issue 28): normal samples of n = 4, 8, 16, 40, 2000 seeded trials each; the
// 95 percent interval of the method used covers the true mean 93 to 97 percent of the time (binomial sd
// 0.5 percent), both when Student t is asked for and when the bootstrap is (which is Student t below
// kBootstrapMinN, where the percentile bootstrap covers about 86 percent at n = 4).
TEST(EnsembleStats, IntervalsCoverAtEverySampleSizeTheyAccept) {
  std::mt19937_64 rng(2028);
  std::normal_distribution<double> noise(10.0, 2.0);
  for (CiMethod method : {CiMethod::student_t, CiMethod::bootstrap}) {
    for (int n : {4, 8, 16, 40}) {
      StatsOptions o;
      o.method = method;
      o.resamples = 1000;
      int covered = 0;
      const int trials = 2000;
      for (int t = 0; t < trials; ++t) {
        std::vector<double> x(n);
        for (double& v : x) v = noise(rng);
        o.seed = static_cast<std::uint64_t>(t + 1);
        const Estimate e = estimate(x, o);
        covered += e.lo <= 10.0 && 10.0 <= e.hi;
        EXPECT_EQ(e.method, n < kBootstrapMinN ? CiMethod::student_t : method);
      }
      const double c = static_cast<double>(covered) / trials;
      EXPECT_GE(c, 0.93) << ci_method_name(method) << " n " << n;
      EXPECT_LE(c, 0.97) << ci_method_name(method) << " n " << n;
    }
  }
}

// Many figures at once (issue 28): 190 independent figures with no real difference, 16 seeds, 100 seeded
// trials. Without a correction nearly every trial flags some figure; after the Benjamini-Hochberg correction
// a trial flags any with probability q = 5 percent (under the complete null BH's FDR is its family-wise error
// rate), so the clean trials are binomial(100, 0.95): at least 89 but for a 1 percent tail. (Real figures
// are correlated, which lowers the chance further.)
TEST(EnsembleFigures, ANullComparisonOfManyFiguresFlagsNoneAfterCorrection) {
  std::mt19937_64 rng(190);
  std::normal_distribution<double> noise(0.0, 1.0);
  int clean = 0, clean_uncorrected = 0;
  std::vector<std::uint64_t> seeds;
  for (std::uint64_t s = 1; s <= 16; ++s) seeds.push_back(s);
  for (int trial = 0; trial < 100; ++trial) {
    std::vector<Realisation> rs;
    for (std::uint64_t s : seeds)
      for (const char* label : {"A", "B"}) {
        Realisation r;
        r.label = label;
        r.seed = s;
        for (int f = 0; f < 190; ++f) r.figures[fmt::format("f{:03d}", f)] = noise(rng);
        rs.push_back(r);
      }
    const auto sum = summarize({{"A", "", "h1"}, {"B", "b.yaml", "h2"}}, seeds, rs, {});
    bool any = false, any_uncorrected = false;
    for (auto it = sum["compare"].begin(); it != sum["compare"].end(); ++it) {
      any |= it.value()["significant"].get<bool>();
      any_uncorrected |= it.value()["significant_uncorrected"].get<bool>();
    }
    clean += !any;
    clean_uncorrected += !any_uncorrected;
    EXPECT_EQ(sum["comparison_correction"]["figures_tested"], 190);
  }
  std::printf("null comparisons without a flag: %d of 100 corrected, %d of 100 uncorrected\n", clean,
              clean_uncorrected);
  EXPECT_GE(clean, 89);
  EXPECT_LE(clean_uncorrected, 5);
}

TEST(EnsembleStats, BenjaminiHochbergQValuesByHand) {
  // p = 0.01, 0.04, 0.03, 0.20 (m = 4): sorted 0.01, 0.03, 0.04, 0.20 -> 4p/rank 0.04, 0.06, 0.0533, 0.20,
  // then the running minimum from the top: 0.04, 0.0533, 0.0533, 0.20.
  const std::vector<double> q = bh_q_values({0.01, 0.04, 0.03, 0.20, NAN});
  EXPECT_NEAR(q[0], 0.04, 1e-12);
  EXPECT_NEAR(q[1], 0.16 / 3.0, 1e-12);
  EXPECT_NEAR(q[2], 0.16 / 3.0, 1e-12);
  EXPECT_NEAR(q[3], 0.20, 1e-12);
  EXPECT_TRUE(std::isnan(q[4]));
  // The paired t test's p-value against boost's own (d = 1, 2, 3, 2: mean 2, sd sqrt(2/3), t = 4.90).
  const PairedEstimate p = paired({0.0, 0.0, 0.0, 0.0}, {1.0, 2.0, 3.0, 2.0});
  const double t = 2.0 / (std::sqrt(2.0 / 3.0) / 2.0);
  EXPECT_NEAR(p.p_value, 2.0 * (1.0 - boost::math::cdf(boost::math::students_t_distribution<double>(3), t)),
              1e-12);
}
