#pragma once
// Every read-only model of a survey (DESIGN.md: a read-only Model beside the changing state): site, grid,
// footprint, conditions, observatory, scheduler parameters and weather parameters. Held by pointer (the
// models refer to each other). Built from a configuration by io (sim::SurveyModel::build), which keeps the
// configuration beside it; nothing here knows how it was configured.
#include <array>

#include "fbsched/astro/almanac.hpp"
#include "fbsched/observatory/observatory.hpp"
#include "fbsched/scheduler/params.hpp"
#include "fbsched/sky/conditions.hpp"
#include "fbsched/sky/footprint.hpp"
#include "fbsched/weather/weather.hpp"

namespace fbsched::sim {

struct SurveyModel {
  // What the models are built from.
  struct Parts {
    astro::Site site;
    astro::AlmanacOptions almanac;
    double start_mjd = 0.0;
    sky::FootprintSpec footprint;
    sky::ConditionsParams conditions;
    observatory::ObservatoryParams observatory;
    scheduler::SchedulerParams scheduler;
    weather::WeatherParams weather;
  };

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

  SurveyModel(Parts p, sky::SkyGrid grid);
  SurveyModel(const SurveyModel&) = delete;
  SurveyModel& operator=(const SurveyModel&) = delete;
};

}  // namespace fbsched::sim
