#pragma once
// Seeing: FWHM_500 at zenith as a function of time. A seeded, time-correlated log-normal series or a replay
// of a CSV file (mjd, fwhm500). Other models plug in by name (weather/registry.hpp).
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "fbsched/weather/series.hpp"

namespace fbsched::weather {

struct SeeingModelParams {
  std::string model = "lognormal";
  double median_fwhm500_arcsec = 0.65;  // Cerro Pachon (Ivezic et al. 2019)
  double sigma_ln = 0.28;
  double correlation_time_h = 1.5;
  double step_min = 5.0;
  std::string csv;
  // Per calendar month (January first), the median FWHM_500 where the site publishes it by season
  // (issue 27), interpolated as the cloud table is; empty: median_fwhm500_arcsec all year.
  std::vector<double> median_fwhm500_by_month_arcsec;
  void validate() const;
};

class SeeingSource {
 public:
  virtual ~SeeingSource() = default;
  // FWHM_500 in arcsec at time mjd (not const: sources may cache).
  virtual double fwhm500_arcsec(double mjd) = 0;
};

// ln FWHM_500 = ln(median) + sigma x, with x a unit-variance AR(1) process sampled every step_min and
// correlated over correlation_time_h, in independent noon-to-noon day blocks (DayBlockSeries).
class LogNormalSeeing final : public SeeingSource {
 public:
  LogNormalSeeing(const SeeingModelParams& params, std::uint64_t seed, double noon_day_fraction);
  double fwhm500_arcsec(double mjd) override;

 private:
  DayBlockSeries ln_fwhm_;
};

// Linear interpolation of a CSV series (columns mjd, fwhm500); a time outside the series is an error.
class ReplaySeeing final : public SeeingSource {
 public:
  explicit ReplaySeeing(const std::string& csv_path);
  double fwhm500_arcsec(double mjd) override;

 private:
  std::string path_;
  std::vector<double> mjd_, value_;
};

}  // namespace fbsched::weather
