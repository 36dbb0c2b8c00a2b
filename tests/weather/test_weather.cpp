#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <random>
#include <vector>

#include "common/scratch.hpp"
#include "fbsched/astro/almanac.hpp"
#include "fbsched/io/model_config.hpp"
#include "fbsched/util/error.hpp"
#include "fbsched/weather/weather.hpp"

namespace fbsched::weather {
namespace {

WeatherParams defaults() {
  return io::weather_params_from(io::Config());
}
const double kNoon = astro::Site{}.local_noon_day_fraction();

TEST(Weather, ValueAtTDependsOnlyOnSeedAndT) {
  Weather a(defaults(), 42, kNoon), b(defaults(), 42, kNoon), c(defaults(), 43, kNoon);
  std::vector<double> times;
  for (int k = 0; k < 400; ++k) times.push_back(60980.0 + 0.37 * k);
  std::vector<double> forward_seeing, forward_cloud;
  for (double t : times) {
    forward_seeing.push_back(a.fwhm500_arcsec(t));
    forward_cloud.push_back(a.cloud_fraction(t));
  }
  // Asked in a shuffled order, with repeats, another instance gives identical values.
  std::vector<int> order(times.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::shuffle(order.begin(), order.end(), std::mt19937(1));
  int differ = 0;
  for (int i : order) {
    EXPECT_EQ(b.fwhm500_arcsec(times[i]), forward_seeing[i]);
    EXPECT_EQ(b.cloud_fraction(times[i]), forward_cloud[i]);
    differ += c.fwhm500_arcsec(times[i]) != forward_seeing[i];
  }
  EXPECT_GT(differ, 390);  // another seed, another series
  for (int n = 0; n < 500; ++n) EXPECT_EQ(a.downtime(n), b.downtime(n));
}

TEST(Seeing, LogNormalMedianScatterAndCorrelation) {
  LogNormalSeeing s(defaults().seeing, 7, kNoon);
  std::vector<double> v;
  for (int k = 0; k < 200000; ++k) v.push_back(s.fwhm500_arcsec(60980.0 + k * 0.013));
  std::vector<double> sorted = v;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  EXPECT_NEAR(sorted[sorted.size() / 2], 0.65, 0.01);
  // Neighbouring samples 5 minutes apart are nearly equal; samples a day apart are not correlated.
  LogNormalSeeing t(defaults().seeing, 7, kNoon);
  double near = 0.0, far = 0.0;
  for (int k = 0; k < 2000; ++k) {
    const double m = 60980.0 + k * 1.1;
    near += std::fabs(std::log(t.fwhm500_arcsec(m)) - std::log(t.fwhm500_arcsec(m + 5.0 / 1440.0)));
    far += std::fabs(std::log(t.fwhm500_arcsec(m)) - std::log(t.fwhm500_arcsec(m + 3.0)));
  }
  EXPECT_LT(near, 0.3 * far);
  EXPECT_GT(far / 2000.0, 0.2);
}

TEST(Clouds, LongRunUsableNightFractionMatchesSetting) {
  // Ten years of nights, sampled every 15 minutes between the -12 deg twilights.
  const astro::Almanac almanac{astro::Site{}};
  for (double target : {0.70, 0.55}) {
    WeatherParams p = defaults();
    p.clouds.usable_fraction = target;
    MarkovClouds clouds(p.clouds, 2024);
    long usable = 0, total = 0;
    for (int night = 0; night < 3653; night += 1) {
      // The night's -12 deg window, from the almanac every 10th night (it changes slowly).
      static astro::NightTimes n;
      if (night % 10 == 0) n = almanac.night_containing(60981.0 + night);
      for (double t = n.evening_night_mjd; t < n.morning_night_mjd; t += 15.0 / 1440.0) {
        const double tt = t + (night % 10);
        usable += clouds.cloud_fraction(tt) < p.clouds.close_fraction;
        ++total;
      }
    }
    EXPECT_NEAR(static_cast<double>(usable) / total, target, 0.02) << target;
  }
}

// Issue 27: a site's monthly tables. Thirty years sampled every 20 minutes: each calendar month's clear
// fraction and median seeing are its configured ones, interpolated at mid-month.
TEST(Weather, MonthlyTablesAreWhatALongRunDelivers) {
  WeatherParams p = defaults();
  // Palomar-like numbers, a wet winter and a dry summer; a seeing table with a bad winter.
  p.clouds.usable_fraction_by_month = {0.55, 0.55, 0.62, 0.72, 0.80, 0.85,
                                       0.78, 0.80, 0.85, 0.80, 0.68, 0.58};
  p.seeing.median_fwhm500_by_month_arcsec = {1.6, 1.5, 1.4, 1.3, 1.2, 1.1, 1.1, 1.1, 1.2, 1.3, 1.4, 1.6};
  p.clouds.validate();
  p.seeing.validate();
  MarkovClouds clouds(p.clouds, 11);
  LogNormalSeeing seeing(p.seeing, 11, kNoon);
  std::array<long, 12> clear{}, total{};
  std::array<std::vector<double>, 12> fwhm;
  for (double t = 51544.5; t < 51544.5 + 30 * 365.25; t += 20.0 / 1440.0) {
    const int month = static_cast<int>(std::fmod(t - 51544.5, 365.25) / 365.25 * 12.0);
    clear[month] += clouds.cloud_fraction(t) < p.clouds.close_fraction;
    ++total[month];
    if (static_cast<long>((t - 51544.5) * 72.0) % 7 == 0) fwhm[month].push_back(seeing.fwhm500_arcsec(t));
  }
  for (int m = 0; m < 12; ++m) {
    // The month's mean of the interpolated table.
    double want = 0.0, want_fwhm = 0.0;
    for (int d = 0; d < 30; ++d) {
      const double t = 51544.5 + (m + (d + 0.5) / 30.0) * 365.25 / 12.0;
      want += monthly_value(p.clouds.usable_fraction_by_month, t) / 30.0;
      want_fwhm += monthly_value(p.seeing.median_fwhm500_by_month_arcsec, t) / 30.0;
    }
    EXPECT_NEAR(static_cast<double>(clear[m]) / total[m], want, 0.04) << "month " << m + 1;
    std::vector<double>& v = fwhm[m];
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    EXPECT_NEAR(v[v.size() / 2], want_fwhm, 0.04 * want_fwhm) << "month " << m + 1;
  }
  // A table of the wrong length, or with a value out of range, is refused.
  p.clouds.usable_fraction_by_month.pop_back();
  EXPECT_THROW(p.clouds.validate(), Error);
  p.seeing.median_fwhm500_by_month_arcsec[3] = 0.0;
  EXPECT_THROW(p.seeing.validate(), Error);
}

// Wind: the series' distribution is the configured Weibull (median, shape), its closures the Weibull's tail,
// its correlation time as configured; none never closes the dome.
TEST(Wind, WeibullSpeedsAndClosuresMatchTheConfiguration) {
  WindParams p;
  p.model = "weibull";
  p.median_m_s = 6.0;
  p.weibull_k = 1.8;
  p.close_m_s = 15.0;
  p.validate();
  WindSeries w(p, 4, kNoon);
  std::vector<double> v;
  long closed = 0;
  for (int k = 0; k < 200000; ++k) {
    const double t = 60980.0 + k * 0.0173;
    v.push_back(w.speed_m_s(t));
    closed += w.too_windy(t);
  }
  std::vector<double> s = v;
  std::nth_element(s.begin(), s.begin() + s.size() / 2, s.end());
  EXPECT_NEAR(s[s.size() / 2], 6.0, 0.15);
  // P(V > 15) = exp(-(15 / lambda)^1.8), lambda = 6 / ln(2)^(1 / 1.8).
  EXPECT_NEAR(static_cast<double>(closed) / v.size(), p.closed_fraction(), 0.01);
  EXPECT_GT(p.closed_fraction(), 0.02);
  // The mean of a Weibull is lambda Gamma(1 + 1 / k).
  double mean = 0.0;
  for (double x : v) mean += x / v.size();
  EXPECT_NEAR(mean, p.scale_m_s() * std::tgamma(1.0 + 1.0 / 1.8), 0.2);
  // Ten minutes apart nearly equal, two days apart independent.
  WindSeries a(p, 4, kNoon);
  double near = 0.0, far = 0.0;
  for (int k = 0; k < 2000; ++k) {
    const double t = 60980.0 + k * 1.3;
    near += std::fabs(a.speed_m_s(t) - a.speed_m_s(t + 10.0 / 1440.0));
    far += std::fabs(a.speed_m_s(t) - a.speed_m_s(t + 2.0));
  }
  EXPECT_LT(near, 0.3 * far);
  WindParams none;
  WindSeries n(none, 4, kNoon);
  for (int k = 0; k < 1000; ++k) EXPECT_FALSE(n.too_windy(60980.0 + k * 0.1));
  p.weibull_k = 0.1;
  EXPECT_THROW(p.validate(), Error);
}

TEST(Clouds, ReplayAndErrors) {
  const std::string path = fbsched::test::scratch("clouds.csv");
  {
    std::ofstream f(path);
    f << "mjd,cloud\n60980.0,0.1\n60980.5,0.8\n";
  }
  ReplayClouds r(path);
  EXPECT_DOUBLE_EQ(r.cloud_fraction(60980.2), 0.1);
  EXPECT_DOUBLE_EQ(r.cloud_fraction(60981.0), 0.8);
  EXPECT_THROW(r.cloud_fraction(60979.0), Error);
  {
    std::ofstream f(path);
    f << "mjd,cloud\n60980.0,1.5\n";
  }
  EXPECT_THROW(ReplayClouds{path}, Error);
  EXPECT_THROW(ReplayClouds{"/nonexistent/clouds.csv"}, Error);
  {
    std::ofstream f(path);
    f << "mjd,fwhm500\n60980.0,0.6\n60981.0,0.8\n";
  }
  ReplaySeeing s(path);
  EXPECT_NEAR(s.fwhm500_arcsec(60980.5), 0.7, 1e-12);
  EXPECT_THROW(s.fwhm500_arcsec(60982.0), Error);
  WeatherParams p = defaults();
  p.clouds.model = "sunny";
  EXPECT_THROW(Weather(p, 1, kNoon), Error);
}

TEST(Downtime, UnscheduledRatesAndScheduledList) {
  WeatherParams p = defaults();
  p.downtime.scheduled.push_back({100, 7});
  const DowntimeModel d(p.downtime, 9);
  for (int n = 100; n < 107; ++n) EXPECT_EQ(d.at_night(n), DowntimeReason::kScheduled);
  // Expected nights lost per night: sum of nights x probability (0.04357 for rubin's table).
  double expected = 0.0;
  for (const auto& r : p.downtime.unscheduled) expected += r.nights * r.probability;
  long down = 0;
  const int nights = 200000;
  for (int n = 1000; n < 1000 + nights; ++n) down += d.at_night(n) == DowntimeReason::kUnscheduled;
  EXPECT_NEAR(static_cast<double>(down) / nights, expected, 0.15 * expected);
  // An outage that starts covers the following nights of its length.
  for (int n = 1000; n < 1000 + nights; ++n) {
    const int len = d.outage_started(n);
    for (int k = 0; k < len; ++k) EXPECT_TRUE(d.is_down(n + k));
  }
  DowntimeParams bad;
  bad.unscheduled.push_back({0, 0.1});
  EXPECT_THROW(DowntimeModel(bad, 1), Error);
}

}  // namespace
}  // namespace fbsched::weather
