#pragma once
// One survey run (issue 24: the one place a run is assembled; `fbsched simulate`, Python's simulate and
// Survey, the ensemble runner and the service use it): the simulator over a read-only model, the store its
// nights go to (an OpSim database from io, or none), the night loop, progress and the summary. In the spirit
// of ceres' Solver::Options / Summary: RunOptions validates itself, the Summary comes back at the end.
#include <cstdint>
#include <functional>
#include <future>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "fbsched/sim/records.hpp"
#include "fbsched/sim/simulator.hpp"
#include "fbsched/sim/summary.hpp"
#include "fbsched/sim/survey_model.hpp"

namespace fbsched::sim {

// Where a run's nights go: io::SurveyOutput (the OpSim database), created once the simulator exists because
// it replays a resumed database into it. Nothing here knows how it stores.
class SurveyStore {
 public:
  virtual ~SurveyStore() = default;
  // The first night still to simulate (0 for a new survey; the next one for a resumed survey).
  virtual int first_night() const = 0;
  // One completed night, whole (a transaction).
  virtual void write_night(const NightResult& r) = 0;
  // The run is over: leave the store complete and self-contained.
  virtual void finish() = 0;
  // The whole survey's records (a resumed run's earlier nights included).
  virtual std::vector<VisitRow> stored_visits() const = 0;
  virtual std::vector<NightRow> stored_nights() const = 0;
  // Targets of opportunity, kept with the survey (a database's table too_events), written when received.
  virtual void write_too_events(const std::vector<TooEventRow>& rows) { (void)rows; }
};

struct RunOptions {
  int nights = 365;                 // the survey's length
  std::uint64_t seed = 1;           // the weather (and dithering) seed
  int explain_top_k = 0;            // candidates kept per decision in the explanations
  bool keep_records = false;        // keep this run's visits and nights in memory (Python's visits)
  std::optional<double> start_mjd;  // the survey's night 0 (none: the model's)
  // The survey has no set length (the next-visit service, which stores what the telescope reports): nights is
  // an upper bound, not a plan, so no memory is set aside for it.
  bool open_ended = false;
  // Each night written on another thread while the next one is simulated, one night at a time and in order
  // (issue 29: the simulate command). A write's error surfaces at the next night's store or at finish(), and
  // the store still holds every night before it, each whole; every access to the store waits for the write.
  bool background_store = false;

  // "" when valid, else the problem in one line (arguments named by `prefix`, "--" for the command line).
  std::string validate(const std::string& prefix = "") const;
  // The survey length from --nights or --years (neither: 365 nights), checked: one of them, in range, at
  // least one night. Throws Error naming the argument.
  static int nights_from(std::optional<long long> nights, std::optional<double> years,
                         const std::string& prefix = "");
};

struct RunProgress {
  int night = 0, first_night = 0,
      nights = 0;           // the night just done, where the run began, the survey's length
  std::int64_t visits = 0;  // visits this run so far
  double elapsed_s = 0.0;
};

class SurveyRun {
 public:
  using StoreFactory = std::function<std::unique_ptr<SurveyStore>(Simulator&)>;
  // Throws Error when the options are invalid (RunOptions::validate) or the store refuses (e.g. a database
  // made with another configuration). store empty: nothing is stored.
  SurveyRun(SurveyModel& model, SimParams params, RunOptions options, const StoreFactory& store = {});

  int first_night() const { return first_; }
  int next_night() const { return next_; }
  int nights() const { return o_.nights; }
  bool done() const { return next_ >= o_.nights; }

  // The next night, simulated and stored.
  const NightResult& step();
  // A night stepped through elsewhere (Python's Survey, on simulator()), stored as step() stores it.
  void store(const NightResult& r);
  // A target of opportunity received while the survey runs (the service, Python): followed up from the next
  // decision on and kept in the store with its definition (JSON) so that a resumed survey has it; its row.
  TooEventRow add_too_event(scheduler::TooEvent event, const std::string& definition);
  // Every remaining night, calling progress after each; then finish().
  void run(const std::function<void(const RunProgress&)>& progress = {});
  // The store completed (idempotent).
  void finish();
  // The store closed and let go (its database's lock with it), finished or not: a database keeps the nights
  // stored so far (resumable). The run can still summarise what it kept.
  void release_store();

  // The whole survey's summary (a resumed run's earlier nights included).
  Summary summary() const;
  // The whole survey's records: from the store when there is one, else this run's (keep_records).
  std::vector<VisitRow> visits() const;
  std::vector<NightRow> night_rows() const;

  Simulator& simulator() { return *sim_; }
  // The store, its night being written (background_store) finished first.
  SurveyStore* store() {
    settle();
    return store_.get();
  }
  std::int64_t decisions() const { return decisions_; }
  double decide_s() const { return decide_s_; }
  std::int64_t visits_this_run() const { return visits_; }
  // This run's records (keep_records), a resumed survey's earlier nights not included.
  const std::vector<VisitRow>& kept_visits() const { return kept_visits_; }
  const std::vector<NightRow>& kept_nights() const { return kept_nights_; }

 private:
  SurveyModel& model_;
  RunOptions o_;
  std::unique_ptr<Simulator> sim_;
  std::unique_ptr<SurveyStore> store_;
  int first_ = 0, next_ = 0;
  bool finished_ = false;
  NightResult last_;
  std::vector<VisitRow> kept_visits_;
  std::vector<NightRow> kept_nights_;
  // The summary as the nights go (a resumed survey's stored nights first): a ten-year run is summarised
  // without reading its two million visits back.
  std::unique_ptr<SummaryBuilder> tally_;
  std::int64_t decisions_ = 0, visits_ = 0;
  double decide_s_ = 0.0;
  // The night being written on the other thread (background_store): its copy, and the write, which is
  // declared after the copy so that it is joined (its future's destructor waits) before the copy goes.
  std::unique_ptr<NightResult> written_;
  mutable std::future<void> writing_;
  // Waits for that write; rethrows its error.
  void settle() const;
};

}  // namespace fbsched::sim
