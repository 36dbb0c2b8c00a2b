#pragma once
// Clouds: the cloud fraction as a function of time. A seeded, seasonal two-state Markov model of clear and
// cloudy blocks (REFERENCE.md section 6: no CTIO log ships with fbsched), or a replay of a CSV (mjd, cloud).
#include <cstdint>
#include <string>
#include <vector>

#include "fbsched/weather/series.hpp"

namespace fbsched::weather {

struct CloudModelParams {
  std::string model = "markov";
  double usable_fraction = 0.70;
  double seasonal_amplitude = 0.08;
  double cloudiest_day_of_year = 180.0;
  double mean_cloudy_block_h = 18.0;
  double close_fraction = 0.3;
  double clear_block_photometric_probability = 0.7;
  std::string csv;
  // Per calendar month (January first), the usable fraction of night time, when a site publishes it by month
  // (issue 27): clear_probability then interpolates linearly between mid-month values, cyclically, and the
  // sinusoid above is not used. Empty: the sinusoid.
  std::vector<double> usable_fraction_by_month;
  // Relative night-length modulation of the site, (L_max - L_min)/(L_max + L_min), and the day of year of the
  // longest night. usable_fraction is a fraction of night time: the seasonal term is offset so that its
  // night-length-weighted mean is usable_fraction (long winter nights are the cloudy ones at Cerro Pachon).
  double night_length_amplitude = 0.0;
  double longest_night_day_of_year = 172.0;
  void validate() const;
  // The clear (usable) probability at time mjd:
  // usable - amplitude [cos(2 pi (doy - cloudiest) / 365.25) - (night_amp / 2) cos(2 pi (cloudiest - longest)
  // / 365.25)].
  double clear_probability(double mjd) const;
};

class CloudSource {
 public:
  virtual ~CloudSource() = default;
  // Cloud fraction in [0, 1] at time mjd.
  virtual double cloud_fraction(double mjd) = 0;
};

// Alternating clear and cloudy blocks with exponential lengths: cloudy blocks average mean_cloudy_block_h,
// clear ones mean_cloudy * p / (1 - p) for the clear probability p of the season, so the long-run clear
// fraction is p. The chain restarts every kEpochDays from its stationary state, seeded by the epoch index:
// the cloud at t is a function of (seed, t) alone.
class MarkovClouds final : public CloudSource {
 public:
  static constexpr double kEpochDays = 30.0;
  MarkovClouds(const CloudModelParams& params, std::uint64_t seed);
  double cloud_fraction(double mjd) override;

 private:
  void fill_epoch(long epoch);
  CloudModelParams params_;
  std::uint64_t seed_;
  long epoch_ = 0;
  bool have_epoch_ = false;
  std::vector<double> block_start_, block_cloud_;
};

// Step-function replay of a CSV series (columns mjd, cloud): the value of the latest row at or before t.
class ReplayClouds final : public CloudSource {
 public:
  explicit ReplayClouds(const std::string& csv_path);
  double cloud_fraction(double mjd) override;

 private:
  std::string path_;
  std::vector<double> mjd_, value_;
};

}  // namespace fbsched::weather
