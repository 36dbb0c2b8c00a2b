#include "fbsched/metrics/stats.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace fbsched::metrics {

Distribution distribution(std::vector<double> v) {
  Distribution d;
  d.count = static_cast<int>(v.size());
  if (v.empty()) return d;
  std::sort(v.begin(), v.end());
  auto q = [&](double f) {
    // Linear interpolation between order statistics (numpy's default).
    const double x = f * (v.size() - 1);
    const std::size_t i = static_cast<std::size_t>(std::floor(x));
    const std::size_t j = std::min(i + 1, v.size() - 1);
    return v[i] + (x - i) * (v[j] - v[i]);
  };
  d.median = q(0.5);
  d.p5 = q(0.05);
  d.p95 = q(0.95);
  const double mean = std::accumulate(v.begin(), v.end(), 0.0) / v.size();
  double var = 0.0;
  for (double x : v) var += (x - mean) * (x - mean);
  d.variance = var / v.size();
  return d;
}

// distribution(v).median of the finite values, by selection instead of a whole sort (the order statistics
// either side of the middle, interpolated as distribution() does: the same value).
double median_of(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  if (v.empty()) return NAN;
  const double x = 0.5 * (v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(std::floor(x));
  const std::size_t j = std::min(i + 1, v.size() - 1);
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(i), v.end());
  const double vi = v[i];
  const double vj = j == i ? vi : *std::min_element(v.begin() + static_cast<std::ptrdiff_t>(j), v.end());
  return vi + (x - i) * (vj - vi);
}

// The same median of integer values given as counts per value: counts[k] of value k, below[k] of value -k
// (a table whose night numbers run backwards somewhere).
double median_of_counts(const std::vector<std::int64_t>& counts, const std::vector<std::int64_t>& below) {
  std::int64_t total = 0;
  for (std::int64_t k : counts) total += k;
  for (std::int64_t k : below) total += k;
  if (total == 0) return NAN;
  const double x = 0.5 * static_cast<double>(total - 1);
  const auto i = static_cast<std::int64_t>(std::floor(x));
  const std::int64_t j = std::min(i + 1, total - 1);
  // The value at order index q (0-based): the most negative first.
  auto at = [&](std::int64_t q) {
    std::int64_t seen = 0;
    for (std::size_t k = below.size(); k-- > 1;) {
      seen += below[k];
      if (seen > q) return -static_cast<double>(k);
    }
    for (std::size_t k = 0; k < counts.size(); ++k) {
      seen += counts[k];
      if (seen > q) return static_cast<double>(k);
    }
    return static_cast<double>(counts.size() - 1);
  };
  const double vi = at(i), vj = at(j);
  return vi + (x - static_cast<double>(i)) * (vj - vi);
}

}  // namespace fbsched::metrics
