#pragma once
// Building blocks shared by the weather models: per-month tables (a site's seasonal statistics) and a
// seeded, time-correlated series in noon-to-noon day blocks (seeing, wind).
#include <cstdint>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "fbsched/util/random.hpp"

namespace fbsched::weather {

// A per-month table (January first) at time mjd, linear between mid-month values and cyclic over the year
// (day of year from the J2000 epoch, good to a day).
double monthly_value(const std::vector<double>& by_month, double mjd);

// An empty table (not given) passes; otherwise it needs 12 values, each inside (lo, hi). The message names
// the key, e.g. "clouds.usable_fraction_by_month".
void validate_monthly_table(const std::string& key, const std::vector<double>& by_month, double lo,
                            double hi);

// A unit-variance Gaussian AR(1) process x sampled every step_min, correlated over correlation_time_h, mapped
// sample by sample through a marginal transform value = f(x, block) and interpolated linearly between
// samples. Each local noon-to-noon day is one independent block seeded by (seed, stream, day), so the value
// at t is a function of (seed, t) alone and the seams fall in daytime.
class DayBlockSeries {
 public:
  using Marginal = std::function<double(double x, long block)>;
  DayBlockSeries(std::uint64_t seed, util::Stream stream, double noon_day_fraction, double step_min,
                 double correlation_time_h, Marginal marginal);
  double value(double mjd);
  double noon_day_fraction() const { return noon_; }

 private:
  void fill_block(long block);
  std::uint64_t seed_;
  util::Stream stream_;
  double noon_, step_min_, correlation_time_h_;
  Marginal marginal_;
  long block_ = 0;
  bool have_block_ = false;
  std::vector<double> value_;
};

}  // namespace fbsched::weather
