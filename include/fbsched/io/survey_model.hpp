#pragma once
// The survey's read-only models (sim::SurveyModel) built from one Config, with the Config kept beside them
// for what is parsed from it later (training, metrics parameters, the database's info rows).
#include <memory>

#include "fbsched/io/config.hpp"
#include "fbsched/sim/survey_model.hpp"

namespace fbsched::io {

struct SurveyModel : sim::SurveyModel {
  Config config;

  static std::unique_ptr<SurveyModel> build(Config config);

  SurveyModel(Config c, sky::SkyGrid g);
};

}  // namespace fbsched::io
