#pragma once
// The order statistics the metrics quote: numpy's default quantiles (linear interpolation between order
// statistics), over values, or over integer values given as counts per value, so that a ten-year survey's
// tens of millions of inter-night gaps need not be kept or sorted.
#include <cstdint>
#include <vector>

#include "fbsched/metrics/metrics.hpp"

namespace fbsched::metrics {

// Median, 5th and 95th percentiles, population variance and count of v (all of it: finite or not).
Distribution distribution(std::vector<double> v);
// distribution(finite values of v).median, by selection (the same value); NaN when none is finite.
double median_of(std::vector<double> v);
// The median of integer values, counts[k] of value k and below[k] of value -k (k >= 1): the value median_of
// gives over the values themselves; NaN when there are none.
double median_of_counts(const std::vector<std::int64_t>& counts, const std::vector<std::int64_t>& below = {});

}  // namespace fbsched::metrics
