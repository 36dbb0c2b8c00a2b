#pragma once
// The survey simulator (DESIGN.md data flow): night by night from the -12 deg evening twilight to the morning
// one, refresh conditions, decide, slew, expose, record, update the feature state; idle when the dome is
// closed or nothing is feasible. Every random input is a function of (seed, time), so a night depends only on
// the feature state it starts with: the state is rebuilt from a database's visits to resume a run.
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "fbsched/astro/almanac.hpp"
#include "fbsched/io/opsim_db.hpp"
#include "fbsched/io/survey_model.hpp"
#include "fbsched/scheduler/scheduler.hpp"
#include "fbsched/weather/weather.hpp"

namespace fbsched::sim {

struct SimParams {
  double conditions_step_min = 5.0;
  double idle_step_min = 5.0;
  int explain_top_k = 0;
};

struct NightResult {
  io::NightRow row;
  std::vector<io::VisitRow> visits;
  std::vector<io::ExplanationRow> explanations;
  double decide_s = 0.0;  // wall time in the scheduler
  int decisions = 0;
  std::vector<float> decision_ms;  // each decision's time in the scheduler
};

class Simulator {
 public:
  Simulator(const io::SurveyModel& model, std::uint64_t seed, SimParams params);

  // Rebuilds the feature state from recorded visits (a resumed run) and sets the next visit id.
  void replay(const std::vector<io::VisitRow>& visits, const std::vector<io::ExplanationRow>& explanations);

  NightResult run_night(int night);
  // The night's -12 deg twilights (NaN when the Sun never gets that low).
  astro::NightTimes night_times(int night) const;

  const scheduler::Scheduler& scheduler() const { return scheduler_; }
  std::int64_t next_visit_id() const { return next_id_; }

 private:
  const io::SurveyModel& m_;
  std::uint64_t seed_;
  SimParams params_;
  astro::Almanac almanac_;
  astro::NightClock clock_;
  weather::Weather weather_;
  scheduler::Scheduler scheduler_;
  scheduler::FeatureState state_;
  sky::Conditions cond_, next_cond_;  // the snapshot in use, and the next one (computed ahead)
  std::int64_t next_id_ = 0;
  std::vector<int> fov_;
};

SimParams sim_params_from(const io::Config& c);

}  // namespace fbsched::sim
