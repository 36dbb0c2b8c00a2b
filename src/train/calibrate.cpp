#include "fbsched/train/calibrate.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "fbsched/util/error.hpp"

namespace fbsched::train {

S1Calibration calibrate_s1(const std::vector<sim::VisitRow>& visits, double quantile) {
  if (!(quantile > 0.0 && quantile < 1.0))
    throw Error(fmt::format("s1 calibration: quantile {} is not in (0, 1)", quantile));
  std::vector<double> slew_s;
  slew_s.reserve(visits.size());
  for (const sim::VisitRow& v : visits)
    if (v.program != "DD" && std::isfinite(v.slew_s) && v.slew_s >= 0.0) slew_s.push_back(v.slew_s);
  if (slew_s.empty()) throw Error("s1 calibration: no survey visits");
  std::sort(slew_s.begin(), slew_s.end());
  // The empirical quantile (lower, as the share of values at or below it must reach the quantile).
  auto at = [&](double q) {
    const std::size_t k = static_cast<std::size_t>(std::ceil(q * static_cast<double>(slew_s.size()))) - 1;
    return slew_s[std::min(k, slew_s.size() - 1)];
  };
  S1Calibration c;
  c.visits = static_cast<long>(slew_s.size());
  c.quantile_s = at(quantile);
  c.median_s = at(0.5);
  if (!(c.quantile_s > 0.0)) throw Error("s1 calibration: the slews' quantile is 0");
  c.s1_per_min = 60.0 / c.quantile_s;
  return c;
}

}  // namespace fbsched::train
