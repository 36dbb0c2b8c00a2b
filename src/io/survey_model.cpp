#include "fbsched/io/survey_model.hpp"

#include "fbsched/io/model_config.hpp"
#include "fbsched/scheduler/scheduler.hpp"

namespace fbsched::io {

SurveyModel::SurveyModel(Config c, sky::SkyGrid g)
    : config(std::move(c)),
      site(site_from(config)),
      almanac(almanac_options_from(config)),
      start_mjd(survey_start_from(config)),
      grid(std::move(g)),
      footprint(grid, footprint_from(config)),
      conditions(grid, conditions_params_from(config)),
      observatory(observatory_params_from(config)),
      scheduler(scheduler_params_from(config)),
      weather(weather_params_from(config)) {
  m5_ref = scheduler::reference_m5(conditions.params(), weather.seeing.median_fwhm500_arcsec);
}

std::unique_ptr<SurveyModel> SurveyModel::build(Config config) {
  sky::SkyGrid g = grid_from(config);
  return std::make_unique<SurveyModel>(std::move(config), std::move(g));
}

}  // namespace fbsched::io
