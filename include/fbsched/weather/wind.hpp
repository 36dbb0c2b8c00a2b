#pragma once
// Wind (issue 27): the dome closes while the wind is above a limit. A seeded, time-correlated series of
// speeds with a Weibull distribution (the usual fit to site wind records), or none (the LSST default: its
// closures are in the cloud model's usable fraction).
#include <cstdint>
#include <string>
#include <vector>

#include "fbsched/weather/series.hpp"

namespace fbsched::weather {

struct WindParams {
  std::string model = "none";  // none | weibull
  double median_m_s = 5.0;     // median wind speed
  double weibull_k = 2.0;      // Weibull shape (2: Rayleigh)
  double correlation_time_h = 3.0;
  double close_m_s = 20.0;  // the dome closes above this
  double step_min = 10.0;
  void validate() const;
  // The Weibull scale lambda giving this median: median = lambda (ln 2)^(1/k).
  double scale_m_s() const;
  // The long-run fraction of time above close_m_s: exp(-(v / lambda)^k).
  double closed_fraction() const;
};

// A Gaussian AR(1) series mapped through the normal and Weibull distributions (a Gaussian copula), in day
// blocks seeded by (seed, block): the speed at t is a function of (seed, t) alone.
class WindSeries {
 public:
  WindSeries(const WindParams& params, std::uint64_t seed, double noon_day_fraction);
  double speed_m_s(double mjd) { return speed_.value(mjd); }
  bool too_windy(double mjd) { return params_.model != "none" && speed_m_s(mjd) > params_.close_m_s; }

 private:
  WindParams params_;
  DayBlockSeries speed_;
};

}  // namespace fbsched::weather
