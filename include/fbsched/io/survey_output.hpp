#pragma once
// The survey database a simulation writes into (issue 5, hardened in issue 13), shared by `fbsched
// simulate`, the Python module and the operations service: a new database is built under a hidden name
// beside the output and renamed into place after its first committed night (a run killed before then
// leaves the output as it was); an existing one is resumed only when it was made with the same
// configuration (with adjust: the same but for the policy) and its nights are the ones this configuration
// gives, and its visits are replayed into the simulator before anything is written. One writer per output
// (a lock file beside it) for the object's life.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "fbsched/io/config.hpp"
#include "fbsched/io/opsim_db.hpp"
#include "fbsched/sim/simulator.hpp"
#include "fbsched/sim/survey_model.hpp"
#include "fbsched/sim/survey_run.hpp"
#include "fbsched/util/file_lock.hpp"

namespace fbsched::io {

struct SurveyOutputOptions {
  int nights = 365;     // the survey's length (a resume never shortens it)
  bool resume = false;  // continue the database at the output (start it when there is none)
  bool force = false;   // replace an existing output (once the new run's first night is committed)
  bool adjust = false;  // with resume: the policy (scheduler, deep_drilling, footprint weights) may change
  // The operations service: visits after the last recorded night (the night in progress when the service
  // stopped) are kept and replayed, not truncated; and a new database is put in place at once (empty).
  bool keep_partial_night = false;
  bool place_now = false;
};

class SurveyOutput : public sim::SurveyStore {
 public:
  // Checks the output (directory, lock, existing file against the options), then creates the database or
  // opens, checks and replays it into sim. Throws Error naming what is wrong; nothing at out changes then.
  SurveyOutput(const std::string& out, const io::Config& config, const sim::SurveyModel& model,
               sim::Simulator& sim, std::uint64_t seed, const SurveyOutputOptions& options);
  // A database not yet in place (no night committed) is discarded.
  ~SurveyOutput() override;
  SurveyOutput(const SurveyOutput&) = delete;
  SurveyOutput& operator=(const SurveyOutput&) = delete;

  // The first night still to simulate (0 for a new database).
  int first_night() const override { return first_; }
  // The configuration keys an adjusted resume changed ("" when none).
  const std::vector<std::string>& adjusted() const { return adjusted_; }
  // One night, in one transaction; the first one moves a new database into place.
  void write_night(const sim::NightResult& r) override;
  void write_too_events(const std::vector<sim::TooEventRow>& rows) override;
  // Merges the write-ahead log and leaves the database complete and self-contained.
  void finish() override;
  std::vector<sim::VisitRow> stored_visits() const override { return db_->visits(); }
  std::vector<sim::NightRow> stored_nights() const override { return db_->nights(); }
  io::OpsimDb& db() { return *db_; }
  const std::string& path() const { return out_; }

 private:
  void place();  // the new database under its own name
  // Opens, checks and replays an existing database (the constructor's resume half).
  void resume_existing(const std::string& out, sim::Simulator& sim, const SurveyOutputOptions& o,
                       const std::vector<std::pair<std::string, std::string>>& info);
  std::string out_, partial_;
  std::optional<util::FileLock> lock_;
  std::optional<io::OpsimDb> db_;
  bool in_place_ = false;
  int first_ = 0;
  std::vector<std::string> adjusted_;
};

// The store of a survey run (sim::SurveyRun) in the OpSim database at out.
sim::SurveyRun::StoreFactory database_store(std::string out, const Config& config,
                                            const sim::SurveyModel& model, std::uint64_t seed,
                                            SurveyOutputOptions options);

}  // namespace fbsched::io
