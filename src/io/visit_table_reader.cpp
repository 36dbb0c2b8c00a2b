#include "fbsched/io/visit_table_reader.hpp"

#include <fmt/format.h>
#include <sqlite3.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <numeric>
#include <set>

#include "fbsched/io/opsim_db.hpp"
#include "fbsched/io/row_reader.hpp"
#include "fbsched/sky/bands.hpp"
#include "fbsched/util/error.hpp"

namespace fbsched::io {

metrics::VisitTable read_visit_table(const std::string& path, const ReadOptions& options) {
  if (!std::filesystem::exists(path)) throw Error(fmt::format("{}: no such database", path));
  sqlite3* db = nullptr;
  // One thread reads this connection: no mutex around each of the tens of millions of column reads.
  if (sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY | SQLITE_OPEN_NOMUTEX, nullptr) != SQLITE_OK) {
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
      "night, {}, {}, {}, {}, {}, {}, {}, {}, {} FROM observations ORDER BY rowid",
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
  // Read in the table's order (no sorter over every column of every row: a ten-year survey's two million
  // rows in a temporary B-tree took most of the read); put in time order below when it is not already.
  {
    sqlite3_stmt* c = nullptr;
    if (sqlite3_prepare_v2(db, "SELECT COUNT(*) FROM observations", -1, &c, nullptr) == SQLITE_OK &&
        sqlite3_step(c) == SQLITE_ROW) {
      const auto rows = static_cast<std::size_t>(std::max<sqlite3_int64>(0, sqlite3_column_int64(c, 0)));
      t.for_each_column([&](auto& v) { v.reserve(rows); });
    }
    sqlite3_finalize(c);
  }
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
  // The columns' rules, looked up once (by name: a search per row and column otherwise).
  static const sim::ColumnRule &r_ra = sim::rule("fieldRA"), &r_dec = sim::rule("fieldDec"),
                               &r_mjd = sim::rule("observationStartMJD"),
                               &r_exp = sim::rule("visitExposureTime"), &r_airmass = sim::rule("airmass"),
                               &r_m5 = sim::rule("fiveSigmaDepth"), &r_fwhm = sim::rule("seeingFwhmEff"),
                               &r_alt = sim::rule("altitude"), &r_az = sim::rule("azimuth"),
                               &r_slew = sim::rule("slewTime"), &r_visit = sim::rule("visitTime"),
                               &r_elong = sim::rule("solarElong"), &r_rot = sim::rule("rotSkyPos");
  int rc;
  while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
    row.at_row(sqlite3_column_int64(s, 0));
    // Ranges: OpSim conventions (REFERENCE.md section 11); MJD as for dates everywhere in fbsched.
    try {
      const double ra = row.real(1, r_ra), dec = row.real(2, r_dec);
      const double mjd = row.real(3, r_mjd);
      const double exposure = row.real(4, r_exp);
      const std::string name = row.text(5, band_col.c_str(), false);
      int band = -1;
      try {
        band = options.band_names.index(name.substr(0, 1));
      } catch (const Error&) {
        row.fail(band_col.c_str(),
                 fmt::format("unknown band '{:.20}' (the survey's are {})", name, options.band_names.list()));
      }
      const double airmass = row.real(6, r_airmass);
      const double m5 = row.real(7, r_m5);
      const int night = row.integer32(8, "night", 0, 10000000);
      const double fwhm = row.real(9, r_fwhm, true);
      const double alt = row.real(10, r_alt, true);
      const double az = row.real(11, r_az, true);
      const double slew = row.real(12, r_slew, true);
      const double visit = row.real(13, r_visit, true);
      const double elong = row.real(14, r_elong, true);
      const std::string reason = row.text(15, "observation_reason");
      const bool twilight = reason.find("twilight_near_sun") != std::string::npos;
      const bool too = reason.rfind("too", 0) == 0;
      const bool dd = reason == "deep_drilling" || reason.rfind("DD", 0) == 0 || reason.rfind("dd", 0) == 0;
      int event = -1;
      if (too && !event_of.empty()) {
        auto it = event_of.find(row.text(16, "target_name"));
        if (it != event_of.end()) event = it->second;
      }
      const double rot_sky = row.real(17, r_rot, true);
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
  // Time order, ties in table order (as ORDER BY observationStartMJD, rowid): fbsched writes its visits in
  // time order, so this is only a check, but a service's reports or another scheduler's table may not be.
  if (!std::is_sorted(t.mjd.begin(), t.mjd.end())) {
    std::vector<std::size_t> order(t.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return t.mjd[a] < t.mjd[b]; });
    auto permute = [&](auto& v) {
      std::remove_reference_t<decltype(v)> out;
      out.reserve(v.size());
      for (std::size_t i : order) out.push_back(v[i]);
      v.swap(out);
    };
    t.for_each_column(permute);
  }
  return t;
}

}  // namespace fbsched::io
