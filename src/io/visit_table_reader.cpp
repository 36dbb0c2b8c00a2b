#include "fbsched/io/visit_table_reader.hpp"

#include <fmt/format.h>
#include <sqlite3.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>

#include "fbsched/io/opsim_db.hpp"
#include "fbsched/io/row_reader.hpp"
#include "fbsched/sky/bands.hpp"
#include "fbsched/util/error.hpp"

namespace fbsched::io {

metrics::VisitTable read_visit_table(const std::string& path, const ReadOptions& options) {
  if (!std::filesystem::exists(path)) throw Error(fmt::format("{}: no such database", path));
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    const std::string msg = db ? sqlite3_errmsg(db) : "cannot open";
    sqlite3_close(db);
    throw Error(fmt::format("cannot open database {}: {}", path, msg));
  }
  struct Closer {
    sqlite3* db;
    ~Closer() { sqlite3_close(db); }
  } closer{db};
  // A table, not a view: a view can compute rows without end (a recursive one hung metrics), and no
  // scheduler writes its visits as one.
  {
    sqlite3_stmt* s = nullptr;
    if (sqlite3_prepare_v2(db, "SELECT type FROM sqlite_master WHERE name = 'observations'", -1, &s,
                           nullptr) != SQLITE_OK) {
      const std::string msg = sqlite3_errmsg(db);
      throw Error(fmt::format("{} is not a readable database: {}", path, msg));
    }
    const int rc = sqlite3_step(s);
    const std::string type = rc == SQLITE_ROW && sqlite3_column_text(s, 0)
                                 ? reinterpret_cast<const char*>(sqlite3_column_text(s, 0))
                                 : "";
    sqlite3_finalize(s);
    if (type.empty()) throw Error(fmt::format("{} has no observations table", path));
    if (type != "table") throw Error(fmt::format("{}: observations is a {}, not a table", path, type));
  }
  std::set<std::string> cols;
  {
    sqlite3_stmt* s = nullptr;
    if (sqlite3_prepare_v2(db, "SELECT name FROM pragma_table_info('observations')", -1, &s, nullptr) !=
        SQLITE_OK)
      throw Error(fmt::format("{} is not a readable database: {}", path, sqlite3_errmsg(db)));
    while (sqlite3_step(s) == SQLITE_ROW)
      cols.insert(reinterpret_cast<const char*>(sqlite3_column_text(s, 0)));
    sqlite3_finalize(s);
  }
  if (cols.empty()) throw Error(fmt::format("{} has no observations table", path));
  const std::string band_col = cols.count("band") ? "band" : (cols.count("filter") ? "filter" : "");
  if (band_col.empty())
    throw Error(fmt::format("{}: observations has neither a band nor a filter column", path));
  for (const char* c : {"fieldRA", "fieldDec", "observationStartMJD", "visitExposureTime", "airmass",
                        "fiveSigmaDepth", "night"})
    if (!cols.count(c)) throw Error(fmt::format("{}: observations has no column {}", path, c));
  auto opt = [&](const char* c) { return cols.count(c) ? std::string(c) : std::string("NULL"); };
  const std::string sql = fmt::format(
      "SELECT rowid, fieldRA, fieldDec, observationStartMJD, visitExposureTime, {}, airmass, fiveSigmaDepth, "
      "night, {}, {}, {}, {}, {}, {}, {}, {}, {} FROM observations ORDER BY observationStartMJD, rowid",
      band_col, opt("seeingFwhmEff"), opt("altitude"), opt("azimuth"), opt("slewTime"), opt("visitTime"),
      opt("solarElong"), opt("observation_reason"), opt("target_name"), opt("rotSkyPos"));
  sqlite3_stmt* s = nullptr;
  if (sqlite3_prepare_v2(db, sql.c_str(), -1, &s, nullptr) != SQLITE_OK)
    throw Error(fmt::format("{}: {}", path, sqlite3_errmsg(db)));
  struct Finalizer {
    sqlite3_stmt* s;
    ~Finalizer() { sqlite3_finalize(s); }
  } finalizer{s};
  metrics::VisitTable t;
  // The survey's targets of opportunity (fbsched's table too_events), read checked.
  std::map<std::string, int> event_of;
  {
    const OpsimDb events_db = OpsimDb::open(path, false);
    for (const sim::TooEventRow& e : events_db.too_events()) {
      event_of.emplace(e.id, static_cast<int>(t.too_events.size()));
      t.too_events.push_back({e.id, e.kind, e.sequence, e.mjd, e.expiry_days, e.first_observable_mjd, e.tiles,
                              e.visits_planned});
    }
  }
  RowReader row(s, path, "observations");
  int rc;
  while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
    row.at_row(sqlite3_column_int64(s, 0));
    // Ranges: OpSim conventions (REFERENCE.md section 11); MJD as for dates everywhere in fbsched.
    try {
      const double ra = row.real(1, sim::rule("fieldRA")), dec = row.real(2, sim::rule("fieldDec"));
      const double mjd = row.real(3, sim::rule("observationStartMJD"));
      const double exposure = row.real(4, sim::rule("visitExposureTime"));
      const std::string name = row.text(5, band_col.c_str(), false);
      int band = -1;
      try {
        band = options.band_names.index(name.substr(0, 1));
      } catch (const Error&) {
        row.fail(band_col.c_str(),
                 fmt::format("unknown band '{:.20}' (the survey's are {})", name, options.band_names.list()));
      }
      const double airmass = row.real(6, sim::rule("airmass"));
      const double m5 = row.real(7, sim::rule("fiveSigmaDepth"));
      const int night = row.integer32(8, "night", 0, 10000000);
      const double fwhm = row.real(9, sim::rule("seeingFwhmEff"), true);
      const double alt = row.real(10, sim::rule("altitude"), true);
      const double az = row.real(11, sim::rule("azimuth"), true);
      const double slew = row.real(12, sim::rule("slewTime"), true);
      const double visit = row.real(13, sim::rule("visitTime"), true);
      const double elong = row.real(14, sim::rule("solarElong"), true);
      const std::string reason = row.text(15, "observation_reason");
      const bool twilight = reason.find("twilight_near_sun") != std::string::npos;
      const bool too = reason.rfind("too", 0) == 0;
      const bool dd = reason == "deep_drilling" || reason.rfind("DD", 0) == 0 || reason.rfind("dd", 0) == 0;
      int event = -1;
      if (too && !event_of.empty()) {
        auto it = event_of.find(row.text(16, "target_name"));
        if (it != event_of.end()) event = it->second;
      }
      const double rot_sky = row.real(17, sim::rule("rotSkyPos"), true);
      t.ra_deg.push_back(ra);
      t.rot_sky_deg.push_back(std::isfinite(rot_sky) ? rot_sky : 0.0);
      t.dec_deg.push_back(dec);
      t.mjd.push_back(mjd);
      t.exposure_s.push_back(exposure);
      t.band.push_back(static_cast<std::int8_t>(band));
      t.airmass.push_back(airmass);
      t.m5.push_back(m5);
      t.night.push_back(night);
      t.fwhm_eff.push_back(fwhm);
      t.alt_deg.push_back(alt);
      t.az_deg.push_back(az);
      t.slew_s.push_back(slew);
      t.visit_s.push_back(visit);
      t.solar_elong_deg.push_back(elong);
      t.twilight.push_back(twilight ? 1 : 0);
      t.too.push_back(too ? 1 : 0);
      t.dd.push_back(dd ? 1 : 0);
      t.too_event.push_back(event);
    } catch (const BadRow& e) {
      if (!options.skip_bad_rows) throw;
      if (t.skipped_rows++ == 0) t.first_skipped = e.what();
    }
  }
  if (rc != SQLITE_DONE) throw Error(fmt::format("{}: corrupt database ({})", path, sqlite3_errstr(rc)));
  return t;
}

}  // namespace fbsched::io
