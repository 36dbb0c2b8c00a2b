#include "fbsched/weather/wind.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "fbsched/util/error.hpp"
#include "fbsched/util/random.hpp"

namespace fbsched::weather {

void WindParams::validate() const {
  if (model != "none" && model != "weibull")
    throw Error(fmt::format("wind.model '{}': none or weibull", model));
  if (!(median_m_s > 0.0 && median_m_s < 100.0)) throw Error("wind.median_m_s must be in (0, 100)");
  if (!(weibull_k >= 0.5 && weibull_k <= 10.0)) throw Error("wind.weibull_k must be in [0.5, 10]");
  if (!(correlation_time_h > 0.0)) throw Error("wind.correlation_time_h must be positive");
  if (!(close_m_s > 0.0)) throw Error("wind.close_m_s must be positive");
  if (!(step_min > 0.0 && step_min <= 120.0)) throw Error("wind.step_min must be in (0, 120]");
}

double WindParams::scale_m_s() const {
  return median_m_s / std::pow(std::log(2.0), 1.0 / weibull_k);
}

double WindParams::closed_fraction() const {
  return model == "none" ? 0.0 : std::exp(-std::pow(close_m_s / scale_m_s(), weibull_k));
}

WindSeries::WindSeries(const WindParams& params, std::uint64_t seed, double noon_day_fraction)
    : params_(params), seed_(seed), noon_(noon_day_fraction) {
  params_.validate();
}

void WindSeries::fill_block(long block) {
  const double step_h = params_.step_min / 60.0;
  const int samples = static_cast<int>(std::ceil(24.0 / step_h)) + 2;
  const double phi = std::exp(-step_h / params_.correlation_time_h);
  const double innovation = std::sqrt(1.0 - phi * phi);
  std::mt19937_64 g = util::make_stream(seed_, util::Stream::kWind, block);
  const double lambda = params_.scale_m_s();
  speed_.resize(samples);
  double x = util::standard_normal(g);  // stationary start
  for (int k = 0; k < samples; ++k) {
    // Normal -> uniform -> Weibull: P(V > v) = exp(-(v / lambda)^k).
    const double u = std::clamp(0.5 * std::erfc(-x / std::sqrt(2.0)), 1e-12, 1.0 - 1e-12);
    speed_[k] = lambda * std::pow(-std::log(1.0 - u), 1.0 / params_.weibull_k);
    x = phi * x + innovation * util::standard_normal(g);
  }
  block_ = block;
  have_block_ = true;
}

double WindSeries::speed_m_s(double mjd) {
  const double day = mjd - noon_;
  const long block = static_cast<long>(std::floor(day));
  if (!have_block_ || block != block_) fill_block(block);
  const double pos = (day - static_cast<double>(block)) * 1440.0 / params_.step_min;
  const int k = std::min(static_cast<int>(pos), static_cast<int>(speed_.size()) - 2);
  const double w = pos - k;
  return (1.0 - w) * speed_[k] + w * speed_[k + 1];
}

}  // namespace fbsched::weather
