#pragma once
// The OpSim-format output database (REFERENCE.md section 11; the rubin_scheduler `observations` table that
// rubin_sim MAF reads), plus `info` (Parameter, Value), `nights` (one row per completed night) and
// `explanations` (one row per visit: why it was chosen). SQLite in WAL mode, one transaction per night, so a
// killed run leaves every completed night and never half of one.
#include <sqlite3.h>

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "fbsched/sim/records.hpp"

namespace fbsched::io {

// The records stored (sim/records.hpp), by their storage's names too.
using sim::ExplanationRow;
using sim::NightRow;
using sim::VisitRow;

class OpsimDb {
 public:
  // Creates a new database at path (which must not exist) or opens an existing one for resuming or reading.
  // wal false: a rollback journal, for a database built under a temporary name and renamed into place.
  static OpsimDb create(const std::string& path, bool wal = true);
  // Process-wide SQLite settings, once, before its first use (create and open call it).
  static void configure_sqlite();
  static OpsimDb open(const std::string& path, bool writable);
  OpsimDb(OpsimDb&& other) noexcept;
  OpsimDb& operator=(OpsimDb&&) = delete;
  ~OpsimDb();

  // Switches a database to WAL mode (after it is in place).
  void enable_wal();
  // Merges the WAL into the database and truncates it; throws unless every page was merged.
  void checkpoint();
  // A finished database: the WAL merged (checked) and the database back in rollback-journal mode, so it is
  // one self-contained file that readers open without creating -wal and -shm files beside it.
  void finish();
  // Closes now, throwing on an error (the destructor closes silently).
  void close();

  void write_info(const std::vector<std::pair<std::string, std::string>>& rows);
  std::vector<std::pair<std::string, std::string>> read_info() const;
  std::optional<std::string> info(const std::string& parameter) const;
  void set_info(const std::string& parameter, const std::string& value);

  void begin();
  void commit();
  void rollback() noexcept;
  void add_visit(const VisitRow& v);
  void add_explanation(const ExplanationRow& e);
  void add_night(const NightRow& n);
  // One night's visits, explanations and night row in one transaction (rolled back on any error).
  void write_night(const std::vector<VisitRow>& visits, const std::vector<ExplanationRow>& explanations,
                   const NightRow& night, const std::vector<sim::TooEventRow>& too_events = {});

  std::vector<VisitRow> visits() const;  // in observationId order
  std::vector<ExplanationRow> explanations() const;
  std::optional<ExplanationRow> explanation(std::int64_t id) const;
  std::vector<NightRow> nights() const;
  // The last completed night, or -1.
  int last_night() const;
  // The operations service (issue 15): reported visits keyed by the client's id, so a report retried after
  // a timeout is stored once. The table (service_reports) is created on first use.
  // Each id keeps the report's content (canonical JSON), so the same id with other content is told apart
  // from a retry (issue 23).
  void ensure_reports_table();
  struct Reported {
    std::int64_t visit = 0;
    std::string content;  // "" for a report stored before contents were kept
  };
  std::optional<Reported> reported_visit(const std::string& client_id) const;
  // One reported visit, its explanation and its client id, in one transaction (rolled back on any error).
  void write_reported(const VisitRow& v, const ExplanationRow& e, const std::string& client_id,
                      const std::string& content);
  // Targets of opportunity (table too_events, created on first use): one row per event, replaced when
  // written again; read checked, in the order they were first written (an empty list when the table is
  // absent, as in rubin's databases).
  void write_too_events(const std::vector<sim::TooEventRow>& rows);
  std::vector<sim::TooEventRow> too_events() const;
  // max(observationId) + 1 (0 for none).
  std::int64_t next_visit_id() const;
  // Visits of one night, and their slew and visit time (s).
  std::pair<int, double> night_activity(int night) const;
  // Deletes visits, explanations and night rows after night (used when resuming past a partial state).
  void truncate_after(int night);

  const std::string& path() const { return path_; }

 private:
  OpsimDb(sqlite3* db, std::string path);
  void exec(const char* sql) const;
  void add_too_events(const std::vector<sim::TooEventRow>& rows);  // inside a transaction
  sqlite3* db_ = nullptr;
  std::string path_;
  sqlite3_stmt* visit_stmt_ = nullptr;
  sqlite3_stmt* expl_stmt_ = nullptr;
};

}  // namespace fbsched::io
