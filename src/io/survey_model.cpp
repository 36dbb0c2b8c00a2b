#include "fbsched/io/survey_model.hpp"

#include "fbsched/io/model_config.hpp"

namespace fbsched::io {
namespace {

sim::SurveyModel::Parts parts_from(const Config& c) {
  sim::SurveyModel::Parts p;
  p.site = site_from(c);
  p.almanac = almanac_options_from(c);
  p.start_mjd = survey_start_from(c);
  p.footprint = footprint_from(c);
  p.conditions = conditions_params_from(c);
  p.observatory = observatory_params_from(c);
  p.scheduler = scheduler_params_from(c);
  p.weather = weather_params_from(c);
  return p;
}

}  // namespace

SurveyModel::SurveyModel(Config c, sky::SkyGrid g)
    : sim::SurveyModel(parts_from(c), std::move(g)), config(std::move(c)) {}

std::unique_ptr<SurveyModel> SurveyModel::build(Config config) {
  sky::SkyGrid g = grid_from(config);
  return std::make_unique<SurveyModel>(std::move(config), std::move(g));
}

}  // namespace fbsched::io
