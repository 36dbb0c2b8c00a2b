#include "fbsched/weather/clouds.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "fbsched/util/csv.hpp"
#include "fbsched/util/error.hpp"
#include "fbsched/util/random.hpp"

namespace fbsched::weather {

using util::exponential;
using util::make_stream;
using util::Stream;
using util::uniform01;

void CloudModelParams::validate() const {
  if (!(usable_fraction > 0.0 && usable_fraction < 1.0))
    throw Error(fmt::format("clouds.usable_fraction {} is out of range (0, 1)", usable_fraction));
  if (!(seasonal_amplitude >= 0.0 && usable_fraction - seasonal_amplitude > 0.0 &&
        usable_fraction + seasonal_amplitude < 1.0))
    throw Error(fmt::format("clouds.seasonal_amplitude {} takes the usable fraction outside (0, 1)",
                            seasonal_amplitude));
  if (!(mean_cloudy_block_h > 0.0)) throw Error("clouds.mean_cloudy_block_h must be positive");
  validate_monthly_table("clouds.usable_fraction_by_month", usable_fraction_by_month, 0.0, 1.0);
  if (!(close_fraction > 0.0 && close_fraction <= 1.0))
    throw Error("clouds.close_fraction must be in (0, 1]");
  if (!(clear_block_photometric_probability >= 0.0 && clear_block_photometric_probability <= 1.0))
    throw Error("clouds.clear_block_photometric_probability must be in [0, 1]");
}

double CloudModelParams::clear_probability(double mjd) const {
  if (!usable_fraction_by_month.empty())
    return std::clamp(monthly_value(usable_fraction_by_month, mjd), 0.001, 0.999);
  // Day of year from the J2000 epoch (MJD 51544.5 = 2000 January 1.5): good to a day, ample for a season.
  const double doy = std::fmod(mjd - 51544.5, 365.25) + 1.0;
  constexpr double kYear = 365.25, kTwoPi = 6.283185307179586;
  // Mean of cos(x - c) weighted by 1 + a cos(x - l) over a year: (a / 2) cos(c - l).
  const double night_mean = 0.5 * night_length_amplitude *
                            std::cos(kTwoPi * (cloudiest_day_of_year - longest_night_day_of_year) / kYear);
  const double p =
      usable_fraction -
      seasonal_amplitude * (std::cos(kTwoPi * (doy - cloudiest_day_of_year) / kYear) - night_mean);
  return std::clamp(p, 0.001, 0.999);
}

MarkovClouds::MarkovClouds(const CloudModelParams& params, std::uint64_t seed)
    : params_(params), seed_(seed) {
  params_.validate();
}

void MarkovClouds::fill_epoch(long epoch) {
  std::mt19937_64 g = make_stream(seed_, Stream::kClouds, epoch);
  const double start = static_cast<double>(epoch) * kEpochDays;
  const double end = start + kEpochDays;
  block_start_.clear();
  block_cloud_.clear();
  double t = start;
  bool clear = uniform01(g) < params_.clear_probability(t);
  while (t < end) {
    const double p = params_.clear_probability(t);
    const double cloudy_h = params_.mean_cloudy_block_h;
    const double mean_h = clear ? cloudy_h * p / (1.0 - p) : cloudy_h;
    double cloud;
    if (clear) {
      cloud = uniform01(g) < params_.clear_block_photometric_probability
                  ? 0.0
                  : uniform01(g) * params_.close_fraction * 0.999;
    } else {
      cloud = params_.close_fraction + uniform01(g) * (1.0 - params_.close_fraction);
    }
    block_start_.push_back(t);
    block_cloud_.push_back(cloud);
    t += exponential(g, mean_h) / 24.0;
    clear = !clear;
  }
  epoch_ = epoch;
  have_epoch_ = true;
}

double MarkovClouds::cloud_fraction(double mjd) {
  const long epoch = static_cast<long>(std::floor(mjd / kEpochDays));
  if (!have_epoch_ || epoch != epoch_) fill_epoch(epoch);
  const auto it = std::upper_bound(block_start_.begin(), block_start_.end(), mjd);
  return block_cloud_[static_cast<std::size_t>(it - block_start_.begin()) - 1];
}

ReplayClouds::ReplayClouds(const std::string& csv_path) : path_(csv_path) {
  const util::CsvTable t = util::read_csv(csv_path);
  const int cm = t.column("mjd"), cv = t.column("cloud");
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    const double m = t.number(r, cm), v = t.number(r, cv);
    if (!mjd_.empty() && !(m > mjd_.back())) t.fail_row(r, "mjd values must increase");
    if (!(v >= 0.0 && v <= 1.0)) t.fail_row(r, fmt::format("cloud {} is out of range [0, 1]", v));
    mjd_.push_back(m);
    value_.push_back(v);
  }
  if (mjd_.empty()) throw Error(fmt::format("{}: a cloud series needs at least one row", csv_path));
}

double ReplayClouds::cloud_fraction(double mjd) {
  if (mjd < mjd_.front())
    throw Error(fmt::format("cloud series {} starts at MJD {}, after {}", path_, mjd_.front(), mjd));
  const auto it = std::upper_bound(mjd_.begin(), mjd_.end(), mjd);
  return value_[static_cast<std::size_t>(it - mjd_.begin()) - 1];
}

}  // namespace fbsched::weather
