#include "fbsched/weather/series.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "fbsched/util/error.hpp"

namespace fbsched::weather {

double monthly_value(const std::vector<double>& by_month, double mjd) {
  constexpr double kYear = 365.25;
  double doy = std::fmod(mjd - 51544.5, kYear);  // days since January 1.5
  if (doy < 0.0) doy += kYear;
  // Month m (0-11) centred at (m + 0.5) / 12 of the year.
  const double pos = doy / kYear * 12.0 - 0.5;
  const double fl = std::floor(pos);
  const int m0 = (static_cast<int>(fl) + 12) % 12, m1 = (m0 + 1) % 12;
  const double w = pos - fl;
  return (1.0 - w) * by_month[m0] + w * by_month[m1];
}

void validate_monthly_table(const std::string& key, const std::vector<double>& by_month, double lo,
                            double hi) {
  if (by_month.empty()) return;
  if (by_month.size() != 12) throw Error(fmt::format("{} has {} values (12 months)", key, by_month.size()));
  for (double f : by_month)
    if (!(f > lo && f < hi)) throw Error(fmt::format("{}: {} is out of range ({}, {})", key, f, lo, hi));
}

DayBlockSeries::DayBlockSeries(std::uint64_t seed, util::Stream stream, double noon_day_fraction,
                               double step_min, double correlation_time_h, Marginal marginal)
    : seed_(seed),
      stream_(stream),
      noon_(noon_day_fraction),
      step_min_(step_min),
      correlation_time_h_(correlation_time_h),
      marginal_(std::move(marginal)) {}

void DayBlockSeries::fill_block(long block) {
  const double step_h = step_min_ / 60.0;
  const int samples = static_cast<int>(std::ceil(24.0 / step_h)) + 2;
  const double phi = std::exp(-step_h / correlation_time_h_);
  const double innovation = std::sqrt(1.0 - phi * phi);
  std::mt19937_64 g = util::make_stream(seed_, stream_, block);
  value_.resize(samples);
  double x = util::standard_normal(g);  // stationary start
  for (int k = 0; k < samples; ++k) {
    value_[k] = marginal_(x, block);
    x = phi * x + innovation * util::standard_normal(g);
  }
  block_ = block;
  have_block_ = true;
}

double DayBlockSeries::value(double mjd) {
  const double day = mjd - noon_;
  const long block = static_cast<long>(std::floor(day));
  if (!have_block_ || block != block_) fill_block(block);
  const double pos = (day - static_cast<double>(block)) * 1440.0 / step_min_;
  const int k = std::min(static_cast<int>(pos), static_cast<int>(value_.size()) - 2);
  const double w = pos - k;
  return (1.0 - w) * value_[k] + w * value_[k + 1];
}

}  // namespace fbsched::weather
