#include "fbsched/sim/survey_model.hpp"

#include "fbsched/scheduler/scheduler.hpp"

namespace fbsched::sim {

SurveyModel::SurveyModel(Parts p, sky::SkyGrid g)
    : site(std::move(p.site)),
      almanac(p.almanac),
      start_mjd(p.start_mjd),
      grid(std::move(g)),
      footprint(grid, std::move(p.footprint)),
      conditions(grid, std::move(p.conditions)),
      observatory(std::move(p.observatory)),
      scheduler(std::move(p.scheduler)),
      weather(std::move(p.weather)) {
  m5_ref = scheduler::reference_m5(conditions.params(), weather.seeing.median_fwhm500_arcsec);
}

}  // namespace fbsched::sim
