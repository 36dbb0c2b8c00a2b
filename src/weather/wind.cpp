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

namespace {
// Normal -> uniform -> Weibull: P(V > v) = exp(-(v / lambda)^k).
DayBlockSeries::Marginal weibull_marginal(const WindParams& p) {
  const double lambda = p.scale_m_s(), k = p.weibull_k;
  return [lambda, k](double x, long) {
    const double u = std::clamp(0.5 * std::erfc(-x / std::sqrt(2.0)), 1e-12, 1.0 - 1e-12);
    return lambda * std::pow(-std::log(1.0 - u), 1.0 / k);
  };
}
const WindParams& validated(const WindParams& p) {
  p.validate();
  return p;
}
}  // namespace

WindSeries::WindSeries(const WindParams& params, std::uint64_t seed, double noon_day_fraction)
    : params_(validated(params)),
      speed_(seed, util::Stream::kWind, noon_day_fraction, params.step_min, params.correlation_time_h,
             weibull_marginal(params)) {}

}  // namespace fbsched::weather
