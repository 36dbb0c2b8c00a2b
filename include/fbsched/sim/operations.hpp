#pragma once
// The operations side of a survey (issue 15; issue 24 moved it out of Simulator): a decision at any moment of
// the survey for a telescope state the caller gives, from the conditions snapshot the night loop would use at
// that moment (so a client that plays the telescope with the simulator's models gets the simulated survey),
// with measured seeing and cloud, when given, in place of the weather model's; and the visits the telescope
// reports, into the feature state. The snapshot times, the closed-dome rule and the wait after "no visit" are
// the night loop's (simulator.cpp). Used by the next-visit service (ops::Service); not thread safe (the
// service holds its state lock around every call).
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "fbsched/scheduler/scheduler.hpp"
#include "fbsched/sim/records.hpp"
#include "fbsched/sim/simulator.hpp"

namespace fbsched::sim {

// What the telescope measured, in place of the weather model's values (NaN, -1: as the model says).
struct Measured {
  double fwhm500_arcsec = NAN;  // zenith seeing at 500 nm
  double cloud = NAN;           // cloud fraction
  int dome_open = -1;           // 1 open, 0 closed, -1 as the weather model says
};

// Whether a moment of the survey can be observed, and if not why and when to ask again.
struct Moment {
  int night = -1;
  bool observable = false;  // inside the night, no downtime, the dome open
  bool downtime = false;    // scheduled or unscheduled downtime tonight
  std::string why;          // why not
  double retry_mjd = NAN;   // when asking again makes sense
  double night_start_mjd = NAN, night_end_mjd = NAN;
};

class Operations {
 public:
  // The simulator whose models, weather, scheduler and feature state the operations use (not owned).
  explicit Operations(Simulator& sim) : sim_(sim) {}

  Moment moment(double mjd, const Measured& measured) const;
  // Decides at mjd, which moment() says is observable. With no visit, retry_mjd says when to ask again.
  // A decision about a later night than the state's is made on a copy that has begun that night (issue 23:
  // a read never changes the state the reports depend on).
  // valid_until_mjd: when the snapshot the answer came from is replaced (the next conditions step, or the
  // night's end): asked again before then with the same state, the answer is the same.
  scheduler::Decision decide_at(double mjd, const observatory::TelescopeState& telescope,
                                const Measured& measured, double* retry_mjd,
                                double* valid_until_mjd = nullptr);
  // A reported visit into the feature state, beginning its night if it is a new one (night order only).
  void record_reported(const VisitRow& v, int cell, int dd_field);
  // The models' row for a visit at mjd of (ra, dec) in band: conditions, depth, Sun and Moon (slew fields 0).
  VisitRow model_visit(double mjd, double ra_deg, double dec_deg, int band, const Measured& measured) const;
  // The seeing and cloud the models give at mjd (fwhm500 and cloud of the row; measured values win).
  VisitRow model_visit_weather(double mjd, const Measured& measured) const;

  const Simulator& simulator() const { return sim_; }

 private:
  void ensure_state_night(int night);
  double fwhm500_at(double mjd, const Measured& m) const;
  double cloud_at(double mjd, const Measured& m) const;

  Simulator& sim_;
  sky::Conditions cond_;                              // the snapshot in use, and what it was computed for
  double key_[3] = {NAN, NAN, NAN};                   // (time, seeing, cloud)
  std::optional<scheduler::FeatureState> lookahead_;  // kept while the state does not change
  int lookahead_night_ = -1;
  std::uint64_t lookahead_version_ = 0;
  std::vector<int> fov_;
};

}  // namespace fbsched::sim
