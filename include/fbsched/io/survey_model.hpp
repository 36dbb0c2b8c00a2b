#pragma once
// Every read-only model of a survey built from one Config: site, grid, footprint, conditions, observatory,
// scheduler parameters and weather parameters. Held by pointer (the models refer to each other).
#include <array>
#include <memory>

#include "fbsched/astro/almanac.hpp"
#include "fbsched/io/config.hpp"
#include "fbsched/observatory/observatory.hpp"
#include "fbsched/scheduler/params.hpp"
#include "fbsched/sky/conditions.hpp"
#include "fbsched/sky/footprint.hpp"
#include "fbsched/weather/weather.hpp"

namespace fbsched::io {

struct SurveyModel {
  Config config;
  astro::Site site;
  astro::AlmanacOptions almanac;
  double start_mjd = 0.0;
  sky::SkyGrid grid;
  sky::Footprint footprint;
  sky::ConditionsModel conditions;
  observatory::Observatory observatory;
  scheduler::SchedulerParams scheduler;
  weather::WeatherParams weather;
  std::array<double, sky::kNumBands> m5_ref{};  // zenith, dark, median seeing

  static std::unique_ptr<SurveyModel> build(Config config);

  SurveyModel(Config c, sky::SkyGrid g);
  SurveyModel(const SurveyModel&) = delete;
  SurveyModel& operator=(const SurveyModel&) = delete;
};

}  // namespace fbsched::io
