#pragma once
// The survey simulator (DESIGN.md data flow): night by night from the -12 deg evening twilight to the morning
// one, refresh conditions, decide, slew, expose, record, update the feature state; idle when the dome is
// closed or nothing is feasible. Every random input is a function of (seed, time), so a night depends only on
// the feature state it starts with: the state is rebuilt from a database's visits to resume a run.
#include <array>
#include <climits>
#include <cmath>
#include <cstdint>
#include <functional>
#include <future>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "fbsched/astro/almanac.hpp"
#include "fbsched/scheduler/scheduler.hpp"
#include "fbsched/sim/conditions_cache.hpp"
#include "fbsched/sim/records.hpp"
#include "fbsched/sim/survey_model.hpp"
#include "fbsched/weather/weather.hpp"

namespace fbsched::sim {

struct SimParams {
  double conditions_step_min = 5.0;
  double idle_step_min = 5.0;
  // The filter in the beam when a night starts: observatory::kNoBand lets the policy choose the first band
  // among the loaded filters (no filter change is charged for it); a band index fixes it (if loaded).
  int first_band = -1;
  int explain_top_k = 0;
  double start_mjd = NAN;    // the survey's night 0 (NaN: the model's start)
  bool explanations = true;  // build each visit's explanation row (JSON); training needs none
  bool prefetch = true;      // compute the next conditions snapshot on another thread
};

struct NightResult {
  sim::NightRow row;
  std::vector<sim::VisitRow> visits;
  std::vector<sim::ExplanationRow> explanations;
  double decide_s = 0.0;  // wall time in the scheduler
  int decisions = 0;
  std::vector<float> decision_ms;  // each decision's time in the scheduler
};

class Simulator {
 public:
  Simulator(const sim::SurveyModel& model, std::uint64_t seed, SimParams params);
  // The same with another policy (theta, basis functions, constraints) than the model's.
  Simulator(const sim::SurveyModel& model, std::uint64_t seed, SimParams params,
            const scheduler::SchedulerParams& policy);

  // Conditions snapshots from (and into) a cache shared with other simulations of the same nights.
  void use_conditions_cache(std::shared_ptr<ConditionsCache> cache) { cache_ = std::move(cache); }
  // The weather-independent part of each snapshot from (and into) a cache shared with simulations of the
  // same nights under other weather (an ensemble, issue 16); this simulation adds its own weather. The
  // visits are the same as without it, bit for bit. No prefetch then (the other cores run the others).
  void use_sky_cache(std::shared_ptr<SkyCache> cache) { sky_cache_ = std::move(cache); }
  // Called after every visit, before the next decision (training updates theta here).
  using VisitHook = std::function<void(const scheduler::Decision&, const sim::VisitRow&)>;
  void on_visit(VisitHook hook) { hook_ = std::move(hook); }
  // Replaces theta from the next decision on.
  void set_theta(const std::vector<double>& theta) { scheduler_.set_theta(theta); }

  // Rebuilds the feature state from recorded visits (a resumed run) and sets the next visit id.
  void replay(const std::vector<sim::VisitRow>& visits, const std::vector<sim::ExplanationRow>& explanations);

  // One night, or its part before stop_mjd: begin_night, then next_decision and execute until next_decision
  // says the night is over, then end_night.
  NightResult run_night(int night, double stop_mjd = INFINITY);

  // Stepping through a night decision by decision (the Python module; an operations service). A night is
  // begun, each decision is asked for and then either executed or replaced by a visit observed instead, and
  // the night is ended, which returns what run_night would have.
  // false: nothing to observe tonight (no astronomical night, or scheduled downtime; the row says which).
  bool begin_night(int night, double stop_mjd = INFINITY);
  // Advances over closed-dome time to the next moment a decision is due, refreshes the conditions, decides.
  // false: the night is over (then call end_night).
  bool next_decision(scheduler::Decision& d);
  // The same without deciding: for a decision made elsewhere (the service's replay client), then execute.
  bool advance();
  // Does what d says: slews, exposes and records the visit (true), or, when d is no visit or its target
  // cannot be reached, waits until the next decision is due (false).
  bool execute(scheduler::Decision& d);
  // Records a visit the telescope made instead of the last decision: at v.mjd (not before the current time)
  // in band v.band at (v.ra_deg, v.dec_deg) for v.exposure_s; the simulator fills in the rest of the row from
  // its models (fields given as NaN), updates the feature state and the telescope, and returns the row.
  const sim::VisitRow& observe(sim::VisitRow v);
  NightResult end_night();
  bool in_night() const { return night_.active; }
  double now_mjd() const { return night_.t; }
  double night_end_mjd() const { return night_.end; }
  const observatory::TelescopeState& telescope() const { return night_.tel; }
  const sky::Conditions& conditions() const { return *cur_; }
  const scheduler::FeatureState& feature_state() const { return state_; }
  // The night so far (visits and explanations recorded since begin_night).
  const NightResult& night_so_far() const { return night_.r; }
  // The night's -12 deg twilights (NaN when the Sun never gets that low).
  astro::NightTimes night_times(int night) const;

  const scheduler::Scheduler& scheduler() const { return scheduler_; }
  std::int64_t next_visit_id() const { return next_id_; }

  // The operations service (issue 15; src/sim/operations.cpp): a decision at any moment of the survey for
  // a telescope state the caller gives, from the conditions snapshot the night loop would use at that moment
  // (so a client that plays the telescope with this simulator's models gets the simulated survey), with
  // measured seeing and cloud, when given, in place of the weather model's; and the visits the telescope
  // reports, into the feature state.
  struct Measured {
    double fwhm500_arcsec = NAN;  // zenith seeing at 500 nm
    double cloud = NAN;           // cloud fraction
    int dome_open = -1;           // 1 open, 0 closed, -1 as the weather model says
  };
  struct Moment {
    int night = -1;
    bool observable = false;  // inside the night, no downtime, the dome open
    bool downtime = false;    // scheduled or unscheduled downtime tonight
    std::string why;          // why not
    double retry_mjd = NAN;   // when asking again makes sense
    double night_start_mjd = NAN, night_end_mjd = NAN;
  };
  Moment moment(double mjd, const Measured& measured);
  // Decides at mjd, which moment() says is observable. With no visit, retry_mjd says when to ask again.
  scheduler::Decision decide_at(double mjd, const observatory::TelescopeState& telescope,
                                const Measured& measured, double* retry_mjd);
  // A reported visit into the feature state, beginning its night if it is a new one (night order only).
  void record_reported(const sim::VisitRow& v, int cell, int dd_field);
  // The models' row for a visit at mjd of (ra, dec) in band: conditions, depth, Sun and Moon (slew fields 0).
  sim::VisitRow model_visit(double mjd, double ra_deg, double dec_deg, int band, const Measured& measured);
  // The seeing and cloud the models give at mjd (fwhm500 and cloud of the row; measured values win).
  sim::VisitRow model_visit_weather(double mjd, const Measured& measured);
  // The filters in the camera on a night (swapped in daytime by the Moon's illumination at sunset).
  observatory::BandMask loaded_for(int night) const;
  // The night index of a moment.
  int night_of(double mjd) const { return clock_.night_index(mjd); }

 private:
  // The night being stepped through.
  struct Night {
    bool active = false, over = false;
    NightResult r;
    double start = 0.0, end = 0.0, t = 0.0, next_refresh = 0.0;
    observatory::TelescopeState tel;
    bool have_cond = false, any_open = false;
    std::future<void> pending;
    double pending_t = NAN;
    double prev_ra = NAN, prev_dec = NAN;
  };
  void refresh_conditions();
  void wait_for_next();
  sim::VisitRow visit_row(const scheduler::Decision& d, const observatory::Slew& s, double t_start,
                          double visit_s);
  void record(const scheduler::Decision& d, sim::VisitRow v, double alt_rad, double az_rad,
              const observatory::Slew& s, double t_end);

  const sim::SurveyModel& m_;
  std::uint64_t seed_;
  SimParams params_;
  astro::Almanac almanac_;
  astro::NightClock clock_;
  weather::Weather weather_;
  scheduler::Scheduler scheduler_;
  scheduler::FeatureState state_;
  sky::Conditions cond_, next_cond_;     // the snapshot in use, and the next one (computed ahead)
  std::uint64_t snapshot_id_ = 0;        // changes with cond_ (the scheduler reuses per-snapshot work)
  const sky::Conditions* cur_ = &cond_;  // the snapshot in use (cond_ or a cached one)
  std::shared_ptr<ConditionsCache> cache_;
  std::shared_ptr<SkyCache> sky_cache_;
  std::shared_ptr<const sky::Conditions> cached_;  // the snapshot in use when it comes from cache_
  VisitHook hook_;
  std::int64_t next_id_ = 0;
  std::vector<int> fov_;
  Night night_;
  mutable std::mutex night_cache_mutex_;
  mutable std::array<std::pair<int, astro::NightTimes>, 4> night_cache_{
      {{INT32_MIN, {}}, {INT32_MIN, {}}, {INT32_MIN, {}}, {INT32_MIN, {}}}};
  mutable std::size_t night_cache_next_ = 0;
  // The operations service's conditions snapshot and what it was computed for.
  sky::Conditions ops_cond_;
  double ops_key_[3] = {NAN, NAN, NAN};
  // A decision about a later night than the state's is made on a copy that has begun that night (issue 23:
  // a read never changes the state the reports depend on); kept while the state does not change.
  std::optional<scheduler::FeatureState> lookahead_;
  int lookahead_night_ = -1;
  std::uint64_t lookahead_version_ = 0;
  void ensure_state_night(int night);
};

// The explanation row of a decision, for visit visit_id (one conversion for the simulator and the service):
// kind, cell, field and cost, and with details the basis-function values, features, exclusions by
// constraint and the kept candidates, as JSON arrays.
ExplanationRow explanation_row(const scheduler::Decision& d, std::int64_t visit_id, bool details = true);

// A visit's conditions columns (airmass, seeing, sky, m5, alt/az, Sun and Moon, LST) from the models.
void fill_conditions(sim::VisitRow& v, const sky::PointConditions& pc, const astro::Frame& frame,
                     double ra_rad, double dec_rad, int band);

}  // namespace fbsched::sim
