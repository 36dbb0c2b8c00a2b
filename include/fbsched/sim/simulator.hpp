#pragma once
// The survey simulator (DESIGN.md data flow): night by night from the -12 deg evening twilight to the morning
// one, refresh conditions, decide, slew, expose, record, update the feature state; idle when the dome is
// closed or nothing is feasible. Every random input is a function of (seed, time), so a night depends only on
// the feature state it starts with: the state is rebuilt from a database's visits to resume a run.
#include <array>
#include <atomic>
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
#include "fbsched/util/task_thread.hpp"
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
  // Rotator dithers (sim.rotator_dither): none, a random angle per night, or one per filter change.
  enum class RotatorDither { kNone, kPerNight, kPerFilterChange };
  RotatorDither rotator_dither = RotatorDither::kNone;
  double rotator_dither_min_deg = -80.0, rotator_dither_max_deg = 80.0;
};

struct NightResult {
  sim::NightRow row;
  std::vector<sim::VisitRow> visits;
  std::vector<sim::ExplanationRow> explanations;
  // The outlooks of the configuration's targets of opportunity alerted by this night (too_outlook.cpp),
  // stored with it.
  std::vector<TooEventRow> too_events;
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
  // The almanac's nights (sunset, twilights, sunrise by night index), shared by simulations of the same site
  // and start: an ensemble's realisations compute each night once (issue 29) instead of once each.
  void use_night_cache(std::shared_ptr<NightCache> cache) {
    if (night_ahead_.valid()) night_ahead_.wait();  // a night computed ahead into the cache it replaces
    nights_ = std::move(cache);
  }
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
  // Every feasible pair's Phi kept after each decision (scheduler().last_phi(); the Python module's
  // policy()).
  void keep_policy_phi(bool on) { scheduler_.keep_phi(on); }
  // Targets of opportunity (issue 26; too_outlook.cpp). An event received while the survey runs, followed up
  // from the next decision on (its index); when the event's region is first observable from this site (in
  // the night, no downtime, the dome open by the weather model, a tile at or below too.airmass_max), from the
  // alert until it expires, and if never, why; and the event's row for the survey database.
  int add_too_event(scheduler::TooEvent event) { return scheduler_.add_too_event(std::move(event)); }
  struct TooOutlook {
    double first_observable_mjd = NAN;  // NaN: not before it expired
    std::string text;                   // "observable at alert", "observable from <time>", or why not
  };
  TooOutlook too_outlook(int event);  // not const: the cloud model caches (a pure function of time)
  TooEventRow too_event_row(int event, std::string definition);
  std::int64_t next_visit_id() const { return next_id_; }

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
    double rot_target_rad = 0.0;  // the rotator angle the slews go to (rotator dithers)
    int rot_draws = 0;            // draws tonight (one per filter change)
  };
  // The next rotator angle of the night (rotator dithers): uniform in the limits, keyed by (seed, night, k).
  double draw_rotator_rad(int night, int k) const;
  void outlook_too_events(int night, std::vector<TooEventRow>& rows);
  void refresh_conditions();
  // Work computed ahead on the second core (the next snapshot, tomorrow's almanac): for a simulation with the
  // machine to itself, prefetch on and no snapshots shared with others (whose cores are busy with them).
  bool prefetching() const { return params_.prefetch && !cache_ && !sky_cache_; }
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
  sky::Conditions cond_, next_cond_;  // the snapshot in use, and the next one (computed ahead)
  // The conditions of the snapshot after the next, computed ahead of it on the second core, and their time
  // (NaN: none). Only the worker's tasks touch them: the task that prepares the next snapshot takes them
  // when they are its time's, and computes its conditions itself when not.
  sky::Conditions ahead_cond_;
  double ahead_t_ = NAN;
  // The next snapshot's constraints that depend only on it, computed ahead with its conditions, unless this
  // thread is already waiting for them (set while it waits for night_.pending).
  scheduler::Scheduler::SnapshotCache next_snapshot_;
  std::atomic<bool> waiting_for_next_{false};
  std::uint64_t snapshot_id_ = 0;        // changes with cond_ (the scheduler reuses per-snapshot work)
  const sky::Conditions* cur_ = &cond_;  // the snapshot in use (cond_ or a cached one)
  std::shared_ptr<ConditionsCache> cache_;
  std::shared_ptr<SkyCache> sky_cache_;
  std::shared_ptr<const sky::Conditions> cached_;  // the snapshot in use when it comes from cache_
  VisitHook hook_;
  std::int64_t next_id_ = 0;
  std::vector<int> fov_;
  std::vector<std::uint8_t> too_outlooked_;  // per event of too.events: its outlook stored
  Night night_;
  // The almanac's nights by index, computed once (shared with the other simulations of an ensemble).
  std::shared_ptr<NightCache> nights_ = std::make_shared<NightCache>();
  friend class Operations;  // the operations side (operations.hpp) decides on this state
  // The next night's almanac, computed on the second core while this night runs (a single simulation); last,
  // so that it is joined before the almanac and the cache it writes go.
  std::future<void> night_ahead_;
  // The thread the next snapshot is computed on (a single simulation; started with the first). Last of all:
  // its destructor runs what is queued, which reads the members above.
  std::unique_ptr<util::TaskThread> snapshot_worker_;
};

// The explanation row of a decision, for visit visit_id (one conversion for the simulator and the service):
// kind, cell, field and cost, and with details the basis-function values, features, exclusions by
// constraint and the kept candidates, as JSON arrays.
ExplanationRow explanation_row(const scheduler::Decision& d, std::int64_t visit_id,
                               const sky::BandNames& names, bool details = true);

// A visit's conditions columns (airmass, seeing, sky, m5, alt/az, Sun and Moon, LST) from the models.
void fill_conditions(sim::VisitRow& v, const sky::PointConditions& pc, const astro::Frame& frame,
                     double ra_rad, double dec_rad, int band);

}  // namespace fbsched::sim
