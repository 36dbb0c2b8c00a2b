#include "fbsched/metrics/visit_table.hpp"

#include <fmt/format.h>
#include <sqlite3.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>

#include "fbsched/sky/bands.hpp"
#include "fbsched/util/error.hpp"

namespace fbsched::metrics {

VisitTable read_visit_table(const std::string& path) {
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
      "SELECT fieldRA, fieldDec, observationStartMJD, visitExposureTime, {}, airmass, fiveSigmaDepth, night, "
      "{}, "
      "{}, {}, {}, {} FROM observations ORDER BY observationStartMJD",
      band_col, opt("seeingFwhmEff"), opt("altitude"), opt("azimuth"), opt("slewTime"), opt("visitTime"));
  sqlite3_stmt* s = nullptr;
  if (sqlite3_prepare_v2(db, sql.c_str(), -1, &s, nullptr) != SQLITE_OK)
    throw Error(fmt::format("{}: {}", path, sqlite3_errmsg(db)));
  VisitTable t;
  auto num = [&](int k) {
    return sqlite3_column_type(s, k) == SQLITE_NULL ? NAN : sqlite3_column_double(s, k);
  };
  int rc;
  while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
    t.ra_deg.push_back(num(0));
    t.dec_deg.push_back(num(1));
    t.mjd.push_back(num(2));
    t.exposure_s.push_back(num(3));
    const unsigned char* b = sqlite3_column_text(s, 4);
    int band = -1;
    try {
      band = sky::band_index(
          sky::band_from_name(b ? std::string(reinterpret_cast<const char*>(b)).substr(0, 1) : ""));
    } catch (const Error&) {
      sqlite3_finalize(s);
      throw Error(fmt::format("{}: visit {} has an unknown band '{}'", path, t.mjd.size(),
                              b ? reinterpret_cast<const char*>(b) : ""));
    }
    t.band.push_back(static_cast<std::int8_t>(band));
    t.airmass.push_back(num(5));
    t.m5.push_back(num(6));
    t.night.push_back(sqlite3_column_int(s, 7));
    t.fwhm_eff.push_back(num(8));
    t.alt_deg.push_back(num(9));
    t.az_deg.push_back(num(10));
    t.slew_s.push_back(num(11));
    t.visit_s.push_back(num(12));
  }
  sqlite3_finalize(s);
  if (rc != SQLITE_DONE) throw Error(fmt::format("{}: corrupt database ({})", path, sqlite3_errstr(rc)));
  return t;
}

}  // namespace fbsched::metrics
