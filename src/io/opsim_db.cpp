#include "fbsched/io/opsim_db.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <string_view>

#include "fbsched/io/row_reader.hpp"
#include "fbsched/sim/record_columns.hpp"
#include "fbsched/sim/record_rules.hpp"
#include "fbsched/util/error.hpp"

namespace fbsched::io {
namespace {

// The observations columns by name, in the schema's order: sim::for_each_column's list, the one every
// place that names them uses.
const std::vector<std::string_view>& observation_columns() {
  static const std::vector<std::string_view> names = [] {
    std::vector<std::string_view> n;
    sim::for_each_column([&](const char* name, auto) { n.emplace_back(name); });
    return n;
  }();
  return names;
}

using sim::check_explanation_row;
using sim::check_night_row;
using sim::check_visit_row;
using sim::kMaxMjd;
using sim::kMinMjd;
using sim::rule;

// The observations table (REFERENCE.md section 11), in the column order of rubin_scheduler's output.
constexpr const char* kObservationsSchema = R"(CREATE TABLE observations (
  observationId INTEGER PRIMARY KEY, fieldRA REAL, fieldDec REAL, observationStartMJD REAL,
  visitExposureTime REAL, band TEXT, filter TEXT, rotSkyPos REAL, numExposures INTEGER, airmass REAL,
  seeingFwhm500 REAL, seeingFwhmEff REAL, seeingFwhmGeom REAL, skyBrightness REAL, night INTEGER,
  slewTime REAL, visitTime REAL, slewDistance REAL, fiveSigmaDepth REAL, altitude REAL, azimuth REAL,
  paraAngle REAL, cloud REAL, moonAlt REAL, sunAlt REAL, moonAz REAL, sunAz REAL, moonRA REAL, moonDec REAL,
  sunRA REAL, sunDec REAL, moonDistance REAL, solarElong REAL, moonPhase REAL, observationStartLST REAL,
  cummTelAz REAL, rotTelPos REAL, scheduler_note TEXT, target_name TEXT, observation_reason TEXT,
  science_program TEXT))";

constexpr int kVisitColumns = 41;

// SQLite's message plus the operating system's reason when there is one ("disk I/O error (No space left on
// device)"), so a full disk or a file-size limit says so.
std::string why(sqlite3* db, int rc) {
  std::string msg = db ? sqlite3_errmsg(db) : sqlite3_errstr(rc);
  const int sys = db ? sqlite3_system_errno(db) : 0;
  if (sys != 0) msg += fmt::format(" ({})", std::strerror(sys));
  return msg;
}

void check(int rc, sqlite3* db, const std::string& what) {
  if (rc != SQLITE_OK && rc != SQLITE_DONE && rc != SQLITE_ROW)
    throw Error(fmt::format("database: {}: {}", what, why(db, rc)));
}

struct Stmt {
  sqlite3_stmt* s = nullptr;
  Stmt(sqlite3* db, const char* sql) { check(sqlite3_prepare_v2(db, sql, -1, &s, nullptr), db, sql); }
  ~Stmt() { sqlite3_finalize(s); }
  bool step(sqlite3* db) {
    const int rc = sqlite3_step(s);
    check(rc, db, "query");
    return rc == SQLITE_ROW;
  }
  double d(int i) const { return sqlite3_column_double(s, i); }
  int i(int k) const { return sqlite3_column_int(s, k); }
  std::int64_t l(int k) const { return sqlite3_column_int64(s, k); }
  std::string t(int k) const {
    const unsigned char* p = sqlite3_column_text(s, k);
    return p ? reinterpret_cast<const char*>(p) : "";
  }
};

}  // namespace

// SQLite keeps allocation statistics by default, under one process-wide mutex taken by every allocation
// of every connection: the realisations of an ensemble, each writing its own database on its own thread,
// then wait for each other (futex waits in sqlite3VdbeExec). fbsched reads no statistics. This must come
// before SQLite's initialisation; if another part of the process has initialised it already (a host's
// Python, say), the call is refused with SQLITE_MISUSE and nothing changes.
void OpsimDb::configure_sqlite() {
  static std::once_flag once;
  std::call_once(once, [] { (void)sqlite3_config(SQLITE_CONFIG_MEMSTATUS, 0); });
}

OpsimDb::OpsimDb(sqlite3* db, std::string path) : db_(db), path_(std::move(path)) {}

OpsimDb::OpsimDb(OpsimDb&& o) noexcept
    : db_(o.db_), path_(std::move(o.path_)), visit_stmt_(o.visit_stmt_), expl_stmt_(o.expl_stmt_) {
  o.db_ = nullptr;
  o.visit_stmt_ = o.expl_stmt_ = nullptr;
}

OpsimDb::~OpsimDb() {
  sqlite3_finalize(visit_stmt_);
  sqlite3_finalize(expl_stmt_);
  if (db_) sqlite3_close(db_);
}

void OpsimDb::exec(const char* sql) const {
  char* err = nullptr;
  const int rc = sqlite3_exec(db_, sql, nullptr, nullptr, &err);
  if (rc != SQLITE_OK) {
    std::string msg = err ? err : sqlite3_errstr(rc);
    if (const int sys = sqlite3_system_errno(db_); sys != 0) msg += fmt::format(" ({})", std::strerror(sys));
    sqlite3_free(err);
    throw Error(fmt::format("database {}: {}", path_, msg));
  }
}

OpsimDb OpsimDb::create(const std::string& path, bool wal) {
  if (std::filesystem::exists(path)) throw Error(fmt::format("{} already exists", path));
  configure_sqlite();
  sqlite3* db = nullptr;
  const int rc = sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr);
  if (rc != SQLITE_OK) {
    sqlite3_close(db);
    throw Error(fmt::format("cannot create database {}: {}", path, sqlite3_errstr(rc)));
  }
  sqlite3_busy_timeout(db, 10000);
  OpsimDb out(db, path);
  // A database built under a temporary name uses a rollback journal, so that it is one file that can be
  // renamed into place (a WAL file is named after its database); it switches to WAL once in place.
  out.exec(wal ? "PRAGMA journal_mode=WAL; PRAGMA synchronous=NORMAL;"
               : "PRAGMA journal_mode=DELETE; PRAGMA synchronous=FULL;");
  out.exec("BEGIN");
  out.exec(kObservationsSchema);
  out.exec("CREATE TABLE info (Parameter TEXT PRIMARY KEY, Value TEXT)");
  out.exec(
      "CREATE TABLE nights (night INTEGER PRIMARY KEY, start_mjd REAL, end_mjd REAL, status TEXT, visits "
      "INTEGER, open_s REAL)");
  out.exec(
      "CREATE TABLE explanations (observationId INTEGER PRIMARY KEY, kind TEXT, cell INTEGER, dd_field "
      "INTEGER, "
      "cost REAL, phi TEXT, features TEXT, excluded TEXT, candidates TEXT)");
  out.exec("COMMIT");
  return out;
}

OpsimDb OpsimDb::open(const std::string& path, bool writable) {
  if (!std::filesystem::exists(path)) throw Error(fmt::format("{}: no such database", path));
  configure_sqlite();
  sqlite3* db = nullptr;
  const int rc =
      sqlite3_open_v2(path.c_str(), &db, writable ? SQLITE_OPEN_READWRITE : SQLITE_OPEN_READONLY, nullptr);
  if (rc != SQLITE_OK) {
    sqlite3_close(db);
    throw Error(fmt::format("cannot open database {}: {}", path, sqlite3_errstr(rc)));
  }
  // A reader elsewhere (a notebook, `fbsched metrics`, the service's readers) holds a lock for moments: wait
  // for it rather than fail.
  sqlite3_busy_timeout(db, 10000);
  OpsimDb out(db, path);
  try {
    Stmt s(db, "SELECT type FROM sqlite_master WHERE name='observations'");
    if (!s.step(db)) throw Error("no observations table");
    if (s.t(0) != "table") throw Error(fmt::format("observations is a {}, not a table", s.t(0)));
  } catch (const Error& e) {
    throw Error(fmt::format("{} is not an OpSim database ({})", path, e.what()));
  }
  return out;
}

void OpsimDb::enable_wal() {
  Stmt s(db_, "PRAGMA journal_mode=WAL");
  s.step(db_);
  if (s.t(0) != "wal") throw Error(fmt::format("database {}: cannot switch to WAL mode", path_));
  exec("PRAGMA synchronous=NORMAL");
}

void OpsimDb::checkpoint() {
  int log = 0, done = 0;
  const int rc = sqlite3_wal_checkpoint_v2(db_, nullptr, SQLITE_CHECKPOINT_TRUNCATE, &log, &done);
  if (rc != SQLITE_OK)
    throw Error(fmt::format("database {}: final checkpoint failed: {}", path_, why(db_, rc)));
  if (log > 0 && done < log)
    throw Error(fmt::format("database {}: final checkpoint merged {} of {} pages", path_, done, log));
}

void OpsimDb::finish() {
  checkpoint();
  Stmt s(db_, "PRAGMA journal_mode=DELETE");
  s.step(db_);
  if (s.t(0) != "delete") throw Error(fmt::format("database {}: cannot leave WAL mode", path_));
}

void OpsimDb::close() {
  sqlite3_finalize(visit_stmt_);
  sqlite3_finalize(expl_stmt_);
  visit_stmt_ = expl_stmt_ = nullptr;
  if (db_) {
    const int rc = sqlite3_close(db_);
    db_ = nullptr;
    if (rc != SQLITE_OK) throw Error(fmt::format("database {}: cannot close: {}", path_, sqlite3_errstr(rc)));
  }
}

void OpsimDb::write_info(const std::vector<std::pair<std::string, std::string>>& rows) {
  Stmt s(db_, "INSERT OR REPLACE INTO info (Parameter, Value) VALUES (?, ?)");
  exec("BEGIN");
  for (const auto& [k, v] : rows) {
    sqlite3_bind_text(s.s, 1, k.c_str(), -1, SQLITE_TRANSIENT);
    sqlite3_bind_text(s.s, 2, v.c_str(), -1, SQLITE_TRANSIENT);
    try {
      s.step(db_);
    } catch (...) {
      rollback();
      throw;
    }
    sqlite3_reset(s.s);
  }
  exec("COMMIT");
}

void OpsimDb::set_info(const std::string& k, const std::string& v) {
  write_info({{k, v}});
}

std::vector<std::pair<std::string, std::string>> OpsimDb::read_info() const {
  std::vector<std::pair<std::string, std::string>> out;
  Stmt s(db_, "SELECT Parameter, Value FROM info ORDER BY Parameter");
  while (s.step(db_)) out.emplace_back(s.t(0), s.t(1));
  return out;
}

std::optional<std::string> OpsimDb::info(const std::string& parameter) const {
  Stmt s(db_, "SELECT Value FROM info WHERE Parameter = ?");
  sqlite3_bind_text(s.s, 1, parameter.c_str(), -1, SQLITE_TRANSIENT);
  if (s.step(db_)) return s.t(0);
  return std::nullopt;
}

void OpsimDb::begin() {
  exec("BEGIN");
}
void OpsimDb::commit() {
  exec("COMMIT");
}
void OpsimDb::rollback() noexcept {
  // After a failed COMMIT (a full disk) SQLite may have rolled back already; the error that matters is the
  // one being handled, so a rollback never throws over it.
  if (db_ && !sqlite3_get_autocommit(db_)) sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
}

void OpsimDb::add_visit(const VisitRow& v) {
  // What every reader accepts, and nothing else, is stored (issue 23).
  try {
    check_visit_row(v);
  } catch (const Error& e) {
    throw Error(fmt::format("database {}: visit {} not stored: {}", path_, v.id, e.what()));
  }
  if (!visit_stmt_) {
    std::string sql =
        fmt::format("INSERT INTO observations ({}) VALUES (?", fmt::join(observation_columns(), ", "));
    for (int k = 1; k < kVisitColumns; ++k) sql += ",?";
    sql += ")";
    check(sqlite3_prepare_v2(db_, sql.c_str(), -1, &visit_stmt_, nullptr), db_, "prepare insert");
  }
  sqlite3_stmt* s = visit_stmt_;
  int k = 1;
  auto d = [&](double x) { sqlite3_bind_double(s, k++, x); };
  auto t = [&](const std::string& x) { sqlite3_bind_text(s, k++, x.c_str(), -1, SQLITE_TRANSIENT); };
  sqlite3_bind_int64(s, k++, v.id);
  d(v.ra_deg), d(v.dec_deg), d(v.mjd), d(v.exposure_s);
  t(std::string(1, v.band)), t(std::string(1, v.band));
  d(v.rot_sky_deg);
  sqlite3_bind_int(s, k++, v.nexp);
  d(v.airmass), d(v.fwhm500), d(v.fwhm_eff), d(v.fwhm_geom), d(v.sky_mag);
  sqlite3_bind_int(s, k++, v.night);
  d(v.slew_s), d(v.visit_s), d(v.slew_distance_deg), d(v.m5), d(v.alt_deg), d(v.az_deg), d(v.pa_deg),
      d(v.cloud);
  d(v.moon_alt), d(v.sun_alt), d(v.moon_az), d(v.sun_az), d(v.moon_ra), d(v.moon_dec), d(v.sun_ra),
      d(v.sun_dec);
  d(v.moon_distance), d(v.solar_elong), d(v.moon_phase), d(v.lst_deg), d(v.cum_tel_az_deg), d(v.rot_tel_deg);
  t(v.note), t(v.target_name), t(v.reason), t(v.program);
  check(sqlite3_step(s), db_, "insert visit");
  sqlite3_reset(s);
}

void OpsimDb::add_explanation(const ExplanationRow& e) {
  try {
    check_explanation_row(e);
  } catch (const Error& x) {
    throw Error(fmt::format("database {}: explanation of visit {} not stored: {}", path_, e.id, x.what()));
  }
  if (!expl_stmt_)
    check(sqlite3_prepare_v2(
              db_,
              "INSERT INTO explanations (observationId, kind, cell, dd_field, cost, phi, features, excluded, "
              "candidates) VALUES (?,?,?,?,?,?,?,?,?)",
              -1, &expl_stmt_, nullptr),
          db_, "prepare insert");
  sqlite3_stmt* s = expl_stmt_;
  sqlite3_bind_int64(s, 1, e.id);
  sqlite3_bind_text(s, 2, e.kind.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_int(s, 3, e.cell);
  sqlite3_bind_int(s, 4, e.dd_field);
  sqlite3_bind_double(s, 5, e.cost);
  sqlite3_bind_text(s, 6, e.phi.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_text(s, 7, e.features.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_text(s, 8, e.excluded.c_str(), -1, SQLITE_TRANSIENT);
  if (e.candidates.empty())
    sqlite3_bind_null(s, 9);
  else
    sqlite3_bind_text(s, 9, e.candidates.c_str(), -1, SQLITE_TRANSIENT);
  check(sqlite3_step(s), db_, "insert explanation");
  sqlite3_reset(s);
}

void OpsimDb::write_night(const std::vector<VisitRow>& visits,
                          const std::vector<ExplanationRow>& explanations, const NightRow& night,
                          const std::vector<sim::TooEventRow>& too_events) {
  begin();
  try {
    for (const auto& v : visits) add_visit(v);
    for (const auto& e : explanations) add_explanation(e);
    add_night(night);
    if (!too_events.empty()) add_too_events(too_events);
    commit();
  } catch (...) {
    rollback();
    throw;
  }
}

void OpsimDb::add_night(const NightRow& n) {
  try {
    check_night_row(n);
  } catch (const Error& e) {
    throw Error(fmt::format("database {}: night {} not stored: {}", path_, n.night, e.what()));
  }
  Stmt s(db_, "INSERT INTO nights (night, start_mjd, end_mjd, status, visits, open_s) VALUES (?,?,?,?,?,?)");
  sqlite3_bind_int(s.s, 1, n.night);
  sqlite3_bind_double(s.s, 2, n.start_mjd);
  sqlite3_bind_double(s.s, 3, n.end_mjd);
  sqlite3_bind_text(s.s, 4, n.status.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_int(s.s, 5, n.visits);
  sqlite3_bind_double(s.s, 6, n.open_s);
  s.step(db_);
  // The kind of a night's downtime, in a table of its own (a database written before has none, and its
  // nights table keeps its schema: every reader of it reads it as before).
  if (n.status == "downtime" && !n.downtime.empty()) {
    exec("CREATE TABLE IF NOT EXISTS downtime_nights (night INTEGER PRIMARY KEY, kind TEXT)");
    Stmt d(db_, "INSERT OR REPLACE INTO downtime_nights (night, kind) VALUES (?,?)");
    sqlite3_bind_int(d.s, 1, n.night);
    sqlite3_bind_text(d.s, 2, n.downtime.c_str(), -1, SQLITE_TRANSIENT);
    d.step(db_);
  }
}

namespace {

// The columns of a table, by name, in its order.
std::vector<std::string> table_columns(sqlite3* db, const char* table) {
  std::vector<std::string> out;
  Stmt s(db, fmt::format("SELECT name FROM pragma_table_info('{}')", table).c_str());
  while (s.step(db)) out.push_back(s.t(0));
  return out;
}

// SELECT of the named columns (never by position: a table with its columns in another order reads the
// same, and a missing column is an error that names it).
std::string select_named(sqlite3* db, const std::string& path, const char* table,
                         const std::vector<std::string_view>& names, const char* tail) {
  const std::vector<std::string> have = table_columns(db, table);
  for (const std::string_view n : names)
    if (std::find(have.begin(), have.end(), n) == have.end())
      throw Error(fmt::format("{}: table {} has no column {}", path, table, n));
  return fmt::format("SELECT {} FROM {} {}", fmt::join(names, ", "), table, tail);
}

}  // namespace

std::vector<VisitRow> OpsimDb::visits() const {
  std::vector<VisitRow> out;
  const std::string sql =
      select_named(db_, path_, "observations", observation_columns(), "ORDER BY observationId");
  Stmt s(db_, sql.c_str());
  RowReader r(s.s, path_, "observations");
  // Ranges: the shared column rules (visit_rules.hpp), as every writer checks them.
  while (s.step(db_)) {
    VisitRow v;
    int k = 0;
    v.id = r.integer(k++, "observationId", 0, INT64_MAX);
    r.at_row(v.id);
    v.ra_deg = r.real(k++, rule("fieldRA"));
    v.dec_deg = r.real(k++, rule("fieldDec"));
    v.mjd = r.real(k++, rule("observationStartMJD"));
    v.exposure_s = r.real(k++, rule("visitExposureTime"));
    const std::string band = r.text(k++, "band", false);
    // One letter or digit; the telescope's own names are checked by whoever knows them (a resume).
    if (band.size() != 1 || !std::isalnum(static_cast<unsigned char>(band[0])))
      r.fail("band", fmt::format("unknown band '{:.20}'", band));
    v.band = band[0];
    ++k;  // filter
    v.rot_sky_deg = r.real(k++, rule("rotSkyPos"));
    v.nexp = r.integer32(k++, "numExposures", 1, 1000);
    v.airmass = r.real(k++, rule("airmass"));
    v.fwhm500 = r.real(k++, rule("seeingFwhm500"));
    v.fwhm_eff = r.real(k++, rule("seeingFwhmEff"));
    v.fwhm_geom = r.real(k++, rule("seeingFwhmGeom"));
    v.sky_mag = r.real(k++, rule("skyBrightness"));
    v.night = r.integer32(k++, "night", 0, 10000000);
    v.slew_s = r.real(k++, rule("slewTime"));
    v.visit_s = r.real(k++, rule("visitTime"));
    v.slew_distance_deg = r.real(k++, rule("slewDistance"));
    v.m5 = r.real(k++, rule("fiveSigmaDepth"));
    v.alt_deg = r.real(k++, rule("altitude"));
    v.az_deg = r.real(k++, rule("azimuth"));
    v.pa_deg = r.real(k++, rule("paraAngle"));
    v.cloud = r.real(k++, rule("cloud"));
    v.moon_alt = r.real(k++, rule("moonAlt"));
    v.sun_alt = r.real(k++, rule("sunAlt"));
    v.moon_az = r.real(k++, rule("moonAz"));
    v.sun_az = r.real(k++, rule("sunAz"));
    v.moon_ra = r.real(k++, rule("moonRA"));
    v.moon_dec = r.real(k++, rule("moonDec"));
    v.sun_ra = r.real(k++, rule("sunRA"));
    v.sun_dec = r.real(k++, rule("sunDec"));
    v.moon_distance = r.real(k++, rule("moonDistance"));
    v.solar_elong = r.real(k++, rule("solarElong"));
    v.moon_phase = r.real(k++, rule("moonPhase"));
    v.lst_deg = r.real(k++, rule("observationStartLST"));
    v.cum_tel_az_deg = r.real(k++, rule("cummTelAz"));
    v.rot_tel_deg = r.real(k++, rule("rotTelPos"));
    v.note = r.text(k++, "scheduler_note"), v.target_name = r.text(k++, "target_name");
    v.reason = r.text(k++, "observation_reason"), v.program = r.text(k++, "science_program");
    out.push_back(std::move(v));
  }
  return out;
}

namespace {
const std::vector<std::string_view> kExplanationColumns = {
    "observationId", "kind", "cell", "dd_field", "cost", "phi", "features", "excluded", "candidates"};

ExplanationRow read_expl(const Stmt& s, RowReader& r) {
  ExplanationRow e;
  e.id = r.integer(0, "observationId", 0, INT64_MAX);
  r.at_row(e.id);
  e.kind = r.text(1, "kind");
  // Range against the grid and the deep drilling fields is checked where they are known (the simulator).
  e.cell = r.integer32(2, "cell", -1, INT32_MAX);
  e.dd_field = r.integer32(3, "dd_field", -1, INT32_MAX);
  e.cost = s.d(4);
  e.phi = r.text(5, "phi");
  e.features = r.text(6, "features");
  e.excluded = r.text(7, "excluded");
  e.candidates = r.text(8, "candidates");
  return e;
}
}  // namespace

std::vector<ExplanationRow> OpsimDb::explanations() const {
  std::vector<ExplanationRow> out;
  Stmt s(db_,
         select_named(db_, path_, "explanations", kExplanationColumns, "ORDER BY observationId").c_str());
  RowReader r(s.s, path_, "explanations");
  while (s.step(db_)) out.push_back(read_expl(s, r));
  return out;
}

std::optional<ExplanationRow> OpsimDb::explanation(std::int64_t id) const {
  Stmt s(db_,
         select_named(db_, path_, "explanations", kExplanationColumns, "WHERE observationId = ?").c_str());
  sqlite3_bind_int64(s.s, 1, id);
  RowReader r(s.s, path_, "explanations");
  if (s.step(db_)) return read_expl(s, r);
  return std::nullopt;
}

std::vector<NightRow> OpsimDb::nights() const {
  std::vector<NightRow> out;
  Stmt s(db_, select_named(db_, path_, "nights",
                           {"night", "start_mjd", "end_mjd", "status", "visits", "open_s"}, "ORDER BY night")
                  .c_str());
  RowReader r(s.s, path_, "nights");
  while (s.step(db_)) {
    NightRow n;
    n.night = r.integer32(0, "night", 0, 10000000);
    r.at_row(n.night);
    n.status = r.text(3, "status", false);
    if (n.status != "observed" && n.status != "cloudy" && n.status != "downtime" && n.status != "no_night")
      r.fail("status", fmt::format("'{:.20}' is not observed, cloudy, downtime or no_night", n.status));
    // A night without an astronomical night (a polar summer) has no start or end.
    const bool none = n.status == "no_night";
    n.start_mjd = r.real(1, rule("start_mjd"), none);
    n.end_mjd = none ? r.real(2, "end_mjd", kMinMjd, kMaxMjd, true)
                     : r.real(2, "end_mjd", n.start_mjd, n.start_mjd + 1.0);
    n.visits = r.integer32(4, "visits", 0, 100000);
    n.open_s = r.real(5, "open_s", 0.0, 86400.0);
    out.push_back(n);
  }
  if (!table_columns(db_, "downtime_nights").empty()) {
    Stmt d(db_, select_named(db_, path_, "downtime_nights", {"night", "kind"}, "ORDER BY night").c_str());
    RowReader k(d.s, path_, "downtime_nights");
    while (d.step(db_)) {
      const int night = k.integer32(0, "night", 0, 10000000);
      k.at_row(night);
      const std::string kind = k.text(1, "kind", false);
      if (kind != "scheduled" && kind != "unscheduled")
        k.fail("kind", fmt::format("'{:.20}' is not scheduled or unscheduled", kind));
      const auto it = std::lower_bound(out.begin(), out.end(), night,
                                       [](const NightRow& a, int v) { return a.night < v; });
      if (it == out.end() || it->night != night || it->status != "downtime")
        k.fail("night", fmt::format("{} is not a night of downtime in the nights table", night));
      it->downtime = kind;
    }
  }
  return out;
}

void OpsimDb::ensure_reports_table() {
  exec(
      "CREATE TABLE IF NOT EXISTS service_reports (client_id TEXT PRIMARY KEY, observationId INTEGER, "
      "content "
      "TEXT)");
  const std::vector<std::string> cols = table_columns(db_, "service_reports");
  if (std::find(cols.begin(), cols.end(), "content") == cols.end())
    exec("ALTER TABLE service_reports ADD COLUMN content TEXT");
}

std::optional<OpsimDb::Reported> OpsimDb::reported_visit(const std::string& client_id) const {
  Stmt s(db_, "SELECT observationId, content FROM service_reports WHERE client_id = ?");
  sqlite3_bind_text(s.s, 1, client_id.c_str(), -1, SQLITE_TRANSIENT);
  if (!s.step(db_)) return std::nullopt;
  return Reported{s.l(0), s.t(1)};
}

void OpsimDb::write_reported(const VisitRow& v, const ExplanationRow& e, const std::string& client_id,
                             const std::string& content) {
  begin();
  try {
    add_visit(v);
    add_explanation(e);
    Stmt s(db_, "INSERT INTO service_reports (client_id, observationId, content) VALUES (?, ?, ?)");
    sqlite3_bind_text(s.s, 1, client_id.c_str(), -1, SQLITE_TRANSIENT);
    sqlite3_bind_int64(s.s, 2, v.id);
    sqlite3_bind_text(s.s, 3, content.c_str(), -1, SQLITE_TRANSIENT);
    s.step(db_);
    commit();
  } catch (...) {
    rollback();
    throw;
  }
}

namespace {
constexpr const char* kTooEventsSchema =
    "CREATE TABLE IF NOT EXISTS too_events (id TEXT PRIMARY KEY, mjd REAL, ra_deg REAL, dec_deg REAL, "
    "area_deg2 REAL, expiry_days REAL, sequence TEXT, kind TEXT, source TEXT, tiles INTEGER, "
    "visits_planned INTEGER, first_observable_mjd REAL, outlook TEXT, definition TEXT)";
}  // namespace

void OpsimDb::write_too_events(const std::vector<sim::TooEventRow>& rows) {
  begin();
  try {
    add_too_events(rows);
    commit();
  } catch (...) {
    rollback();
    throw;
  }
}

void OpsimDb::add_too_events(const std::vector<sim::TooEventRow>& rows) {
  {
    exec(kTooEventsSchema);
    Stmt s(db_,
           "INSERT OR REPLACE INTO too_events (id, mjd, ra_deg, dec_deg, area_deg2, expiry_days, sequence, "
           "kind, source, tiles, visits_planned, first_observable_mjd, outlook, definition) VALUES (?, ?, ?, "
           "?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
    for (const sim::TooEventRow& e : rows) {
      sqlite3_reset(s.s);
      sqlite3_bind_text(s.s, 1, e.id.c_str(), -1, SQLITE_TRANSIENT);
      sqlite3_bind_double(s.s, 2, e.mjd);
      sqlite3_bind_double(s.s, 3, e.ra_deg);
      sqlite3_bind_double(s.s, 4, e.dec_deg);
      sqlite3_bind_double(s.s, 5, e.area_deg2);
      sqlite3_bind_double(s.s, 6, e.expiry_days);
      sqlite3_bind_text(s.s, 7, e.sequence.c_str(), -1, SQLITE_TRANSIENT);
      sqlite3_bind_text(s.s, 8, e.kind.c_str(), -1, SQLITE_TRANSIENT);
      sqlite3_bind_text(s.s, 9, e.source.c_str(), -1, SQLITE_TRANSIENT);
      sqlite3_bind_int(s.s, 10, e.tiles);
      sqlite3_bind_int64(s.s, 11, e.visits_planned);
      if (std::isfinite(e.first_observable_mjd))
        sqlite3_bind_double(s.s, 12, e.first_observable_mjd);
      else
        sqlite3_bind_null(s.s, 12);
      sqlite3_bind_text(s.s, 13, e.outlook.c_str(), -1, SQLITE_TRANSIENT);
      sqlite3_bind_text(s.s, 14, e.definition.c_str(), -1, SQLITE_TRANSIENT);
      s.step(db_);
    }
  }
}

std::vector<sim::TooEventRow> OpsimDb::too_events() const {
  std::vector<sim::TooEventRow> out;
  const std::vector<std::string> cols = table_columns(db_, "too_events");
  if (cols.empty()) return out;
  Stmt s(db_,
         select_named(db_, path_, "too_events",
                      {"id", "mjd", "ra_deg", "dec_deg", "area_deg2", "expiry_days", "sequence", "kind",
                       "source", "tiles", "visits_planned", "first_observable_mjd", "outlook", "definition"},
                      "ORDER BY rowid")
             .c_str());
  RowReader r(s.s, path_, "too_events");
  std::int64_t row = 0;
  while (s.step(db_)) {
    sim::TooEventRow e;
    r.at_row(row++);
    e.id = r.text(0, "id", false);
    if (e.id.empty() || e.id.size() > 64) r.fail("id", "is not an event id (1 to 64 characters)");
    e.mjd = r.real(1, "mjd", kMinMjd, kMaxMjd);
    e.ra_deg = r.real(2, "ra_deg", 0.0, 360.0);
    e.dec_deg = r.real(3, "dec_deg", -90.0, 90.0);
    e.area_deg2 = r.real(4, "area_deg2", 0.0, 41253.0);
    e.expiry_days = r.real(5, "expiry_days", 0.0, 365.0);
    e.sequence = r.text(6, "sequence", false);
    e.kind = r.text(7, "kind");
    e.source = r.text(8, "source", false);
    if (e.source != "file" && e.source != "service" && e.source != "python")
      r.fail("source", fmt::format("'{:.20}' is not file, service or python", e.source));
    e.tiles = r.integer32(9, "tiles", 0, 1000000);
    e.visits_planned = static_cast<long>(r.integer(10, "visits_planned", 0, INT64_C(1) << 40));
    e.first_observable_mjd = r.real(11, "first_observable_mjd", e.mjd, e.mjd + 366.0, true);
    e.outlook = r.text(12, "outlook");
    e.definition = r.text(13, "definition", false);
    out.push_back(std::move(e));
  }
  return out;
}

std::int64_t OpsimDb::next_visit_id() const {
  Stmt s(db_, "SELECT coalesce(max(observationId) + 1, 0) FROM observations");
  s.step(db_);
  return s.l(0);
}

std::pair<int, double> OpsimDb::night_activity(int night) const {
  Stmt s(db_, "SELECT count(*), coalesce(sum(slewTime + visitTime), 0) FROM observations WHERE night = ?");
  sqlite3_bind_int(s.s, 1, night);
  s.step(db_);
  return {s.i(0), s.d(1)};
}

int OpsimDb::last_night() const {
  Stmt s(db_, "SELECT coalesce(max(night), -1) FROM nights");
  s.step(db_);
  return s.i(0);
}

void OpsimDb::truncate_after(int night) {
  Stmt a(db_,
         "DELETE FROM explanations WHERE observationId IN (SELECT observationId FROM observations WHERE "
         "night > ?)");
  sqlite3_bind_int(a.s, 1, night);
  a.step(db_);
  Stmt b(db_, "DELETE FROM observations WHERE night > ?");
  sqlite3_bind_int(b.s, 1, night);
  b.step(db_);
  Stmt c(db_, "DELETE FROM nights WHERE night > ?");
  sqlite3_bind_int(c.s, 1, night);
  c.step(db_);
  if (!table_columns(db_, "downtime_nights").empty()) {
    Stmt d(db_, "DELETE FROM downtime_nights WHERE night > ?");
    sqlite3_bind_int(d.s, 1, night);
    d.step(db_);
  }
}

}  // namespace fbsched::io
