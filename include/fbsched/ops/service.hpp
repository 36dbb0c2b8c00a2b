#pragma once
// The next-visit service (issue 15): what `fbsched serve` answers over HTTP, without the HTTP. The survey
// database is the one `fbsched simulate` writes (same schema, same info rows): created with the
// configuration recorded, or resumed (refused when the configuration differs) with its visits replayed into
// the feature state, including those of a night in progress. Decisions come from the simulator's operations
// side (sim::Operations, over the survey run's simulator), so a client that plays the telescope with the
// simulator's models gets the simulated survey visit for visit.
//
// Thread safety: any number of threads may call every method. Decisions and the feature state are guarded
// by one lock held only while computing (a decision is ~0.1 ms); database writes by another, so a decision
// never waits behind a write's commit; requests are parsed before either is taken.
#include <chrono>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "fbsched/io/config.hpp"
#include "fbsched/io/survey_model.hpp"
#include "fbsched/io/survey_output.hpp"
#include "fbsched/ops/decision_thread.hpp"
#include "fbsched/sim/operations.hpp"
#include "fbsched/sim/survey_run.hpp"
#include "fbsched/util/error.hpp"

namespace fbsched::ops {

// A bad request: an HTTP status (4xx) and a one-line message that names the field.
class RequestError : public Error {
 public:
  RequestError(int status, const std::string& message) : Error(message), status_(status) {}
  int status() const { return status_; }

 private:
  int status_;
};

class Service {
 public:
  // start_mjd: the survey's night 0 (NaN: the configuration's).
  Service(const io::Config& config, std::uint64_t seed, const std::string& db_path, double start_mjd);

  // POST /v1/next: {"mjd" | "time", "telescope": {...}, "conditions": {...}} -> the visit with its
  // explanation, or {"visit": null, "reason", "retry_mjd"}.
  nlohmann::json next(const nlohmann::json& request);
  // POST /v1/observed: {"id": client id, "visit": {...}} -> {"observationId", "stored": true|false}.
  nlohmann::json observed(const nlohmann::json& request);
  // POST /v1/too: a target-of-opportunity event (io/too_events.hpp; a disc, or a map's credible region as
  // map_nside and map_pixels) -> {"id", "stored", "tiles", "visits_planned", "outlook",
  // "first_observable_mjd"}: followed up from the next /v1/next on, and kept in the database (a restart
  // has it). The same event again is stored once; another under a taken id is refused (409).
  nlohmann::json too(const nlohmann::json& request);
  // GET /v1/prenight?night=N|DATE&realisations=K (8): tonight's forecast from the survey so far
  // (sim/prenight.hpp), for an operator in the afternoon; it changes nothing.
  nlohmann::json prenight(const std::string& night, int realisations);
  nlohmann::json status();
  nlohmann::json explain(std::int64_t visit);

  const io::SurveyModel& model() const { return *model_; }

 private:
  struct Remembered {  // a recent decision, for the explanation of the visit that follows it
    std::string id;
    scheduler::Decision d;
  };
  void close_nights_before(int night);  // night rows for the nights that are over
  struct ParsedDecisionId {
    int night = 0, cell = -1, band = 0, dd_field = -1;
    double mjd = 0.0;
    std::string kind;
  };
  std::string decision_id(int night, double mjd, const scheduler::Decision& d) const;
  std::optional<ParsedDecisionId> parse_decision_id(const std::string& id) const;
  scheduler::Decision decision_from_id(const ParsedDecisionId& id) const;

  io::Config config_;
  std::uint64_t seed_;
  std::unique_ptr<io::SurveyModel> model_;
  std::mutex state_mutex_, db_mutex_, recent_mutex_;
  DecisionThread decisions_;
  std::unique_ptr<sim::SurveyRun> run_;   // the survey: its simulator and its database
  sim::Simulator* sim_ = nullptr;         // run_'s
  io::SurveyOutput* out_ = nullptr;       // run_'s store
  std::unique_ptr<sim::Operations> ops_;  // decisions and reports on sim_
  std::deque<Remembered> recent_;
  int next_night_row_ = 0;          // the first night without a row in table nights
  double last_visit_mjd_ = -1e300;  // the latest reported visit's start
  std::int64_t visits_ = 0;
  std::string config_hash_;
  double start_mjd_ = 0.0;  // the survey's night 0
  std::chrono::steady_clock::time_point started_;
};

}  // namespace fbsched::ops
