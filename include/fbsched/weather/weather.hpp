#pragma once
// The weather of a simulated survey: seeing, clouds and downtime, each from its own seeded stream. Models are
// chosen by name; register_seeing_model / register_cloud_model add new ones without touching this code.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "fbsched/weather/clouds.hpp"
#include "fbsched/weather/downtime.hpp"
#include "fbsched/weather/seeing.hpp"
#include "fbsched/weather/wind.hpp"

namespace fbsched::weather {

struct WeatherParams {
  SeeingModelParams seeing;
  CloudModelParams clouds;
  DowntimeParams downtime;
  WindParams wind;
};

using SeeingFactory = std::function<std::unique_ptr<SeeingSource>(const SeeingModelParams&,
                                                                  std::uint64_t seed, double noon_fraction)>;
using CloudFactory = std::function<std::unique_ptr<CloudSource>(const CloudModelParams&, std::uint64_t seed)>;
// A name taken already is an Error unless replace is true.
void register_seeing_model(const std::string& name, SeeingFactory factory, bool replace = false);
void register_cloud_model(const std::string& name, CloudFactory factory, bool replace = false);
std::unique_ptr<SeeingSource> make_seeing(const SeeingModelParams& p, std::uint64_t seed,
                                          double noon_fraction);
std::unique_ptr<CloudSource> make_clouds(const CloudModelParams& p, std::uint64_t seed);

class Weather {
 public:
  // noon_fraction: the site's local noon as a fraction of the UTC day (Site::local_noon_day_fraction).
  Weather(const WeatherParams& params, std::uint64_t seed, double noon_fraction);
  double fwhm500_arcsec(double mjd) { return seeing_->fwhm500_arcsec(mjd); }
  double cloud_fraction(double mjd) { return clouds_->cloud_fraction(mjd); }
  // The dome closes at cloud >= close_fraction (rubin ModelObservatory), or in wind above wind.close_m_s.
  bool clear_enough(double mjd) {
    return cloud_fraction(mjd) < params_.clouds.close_fraction && !too_windy(mjd);
  }
  double wind_m_s(double mjd) { return wind_.speed_m_s(mjd); }
  bool too_windy(double mjd) { return wind_.too_windy(mjd); }
  DowntimeReason downtime(int night) const { return downtime_.at_night(night); }
  const WeatherParams& params() const { return params_; }

 private:
  WeatherParams params_;
  std::unique_ptr<SeeingSource> seeing_;
  std::unique_ptr<CloudSource> clouds_;
  DowntimeModel downtime_;
  WindSeries wind_;
};

}  // namespace fbsched::weather
