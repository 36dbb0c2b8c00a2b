#include "fbsched/io/visit_table_reader.hpp"

#include <fmt/format.h>
#include <sqlite3.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <filesystem>
#include <limits>
#include <map>
#include <numeric>
#include <set>
#include <thread>

#include "fbsched/io/opsim_db.hpp"
#include "fbsched/io/row_reader.hpp"
#include "fbsched/sky/bands.hpp"
#include "fbsched/util/error.hpp"
#include "fbsched/util/memory.hpp"

namespace fbsched::io {

namespace {

struct Closer {
  sqlite3* db;
  ~Closer() { sqlite3_close(db); }
};

// What one read of the observations table needs: the statement (a rowid range, bound as ?1 and ?2), the
// band column, the options and the too_events' ids.
struct Query {
  std::string path, sql, band_col;
  const ReadOptions* options = nullptr;
  const std::map<std::string, int>* event_of = nullptr;
};

// The rows with rowid in [lo, hi], in rowid order, appended to t, with room reserved for `reserve` of them.
void read_rows(sqlite3* db, const Query& q, sqlite3_int64 lo, sqlite3_int64 hi, std::size_t reserve,
               metrics::VisitTable& t) {
  sqlite3_stmt* s = nullptr;
  if (sqlite3_prepare_v2(db, q.sql.c_str(), -1, &s, nullptr) != SQLITE_OK)
    throw Error(fmt::format("{}: {}", q.path, sqlite3_errmsg(db)));
  struct Finalizer {
    sqlite3_stmt* s;
    ~Finalizer() { sqlite3_finalize(s); }
  } finalizer{s};
  sqlite3_bind_int64(s, 1, lo);
  sqlite3_bind_int64(s, 2, hi);
  // Room for the rows before they are read, in huge pages (their first touch in 4 KiB page faults was a
  // tenth of the metrics' time).
  t.for_each_column([&](auto& v) { util::reserve_huge(v, reserve); });
  RowReader row(s, q.path, "observations");
  // The columns' rules, looked up once (by name: a search per row and column otherwise).
  static const sim::ColumnRule &r_ra = sim::rule("fieldRA"), &r_dec = sim::rule("fieldDec"),
                               &r_mjd = sim::rule("observationStartMJD"),
                               &r_exp = sim::rule("visitExposureTime"), &r_airmass = sim::rule("airmass"),
                               &r_m5 = sim::rule("fiveSigmaDepth"), &r_fwhm = sim::rule("seeingFwhmEff"),
                               &r_alt = sim::rule("altitude"), &r_az = sim::rule("azimuth"),
                               &r_slew = sim::rule("slewTime"), &r_visit = sim::rule("visitTime"),
                               &r_elong = sim::rule("solarElong"), &r_rot = sim::rule("rotSkyPos");
  // Each row's values written in place (push_back per value cost more), into columns grown a block of rows at
  // a time inside the room reserved above (past it, the vectors reallocate as they would).
  constexpr std::size_t kBlockRows = 65536;
  std::size_t rows_read = 0;
  auto put = [&](auto& v, auto x) { v[rows_read] = x; };
  int rc;
  while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
    row.at_row(sqlite3_column_int64(s, 0));
    // Ranges: OpSim conventions (REFERENCE.md section 11); MJD as for dates everywhere in fbsched.
    try {
      const double ra = row.real(1, r_ra), dec = row.real(2, r_dec);
      const double mjd = row.real(3, r_mjd);
      const double exposure = row.real(4, r_exp);
      const std::string name = row.text(5, q.band_col.c_str(), false);
      int band = -1;
      try {
        band = q.options->band_names.index(name.substr(0, 1));
      } catch (const Error&) {
        row.fail(q.band_col.c_str(), fmt::format("unknown band '{:.20}' (the survey's are {})", name,
                                                 q.options->band_names.list()));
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
      if (too && !q.event_of->empty()) {
        auto it = q.event_of->find(row.text(16, "target_name"));
        if (it != q.event_of->end()) event = it->second;
      }
      const double rot_sky = row.real(17, r_rot, true);
      if (rows_read == t.mjd.size())
        t.for_each_column([&](auto& v) {
          v.resize(v.capacity() > rows_read ? std::min(v.capacity(), rows_read + kBlockRows)
                                            : rows_read + kBlockRows);
        });
      put(t.ra_deg, ra);
      put(t.rot_sky_deg, std::isfinite(rot_sky) ? rot_sky : 0.0);
      put(t.dec_deg, dec);
      put(t.mjd, mjd);
      put(t.exposure_s, exposure);
      put(t.band, static_cast<std::int8_t>(band));
      put(t.airmass, airmass);
      put(t.m5, m5);
      put(t.night, night);
      put(t.fwhm_eff, fwhm);
      put(t.alt_deg, alt);
      put(t.az_deg, az);
      put(t.slew_s, slew);
      put(t.visit_s, visit);
      put(t.solar_elong_deg, elong);
      put(t.twilight, twilight ? 1 : 0);
      put(t.too, too ? 1 : 0);
      put(t.dd, dd ? 1 : 0);
      put(t.too_event, event);
      ++rows_read;
    } catch (const BadRow& e) {
      if (!q.options->skip_bad_rows) throw;
      if (t.skipped_rows++ == 0) t.first_skipped = e.what();
    }
  }
  if (rc != SQLITE_DONE) throw Error(fmt::format("{}: corrupt database ({})", q.path, sqlite3_errstr(rc)));
  t.for_each_column([&](auto& v) { v.resize(rows_read); });
}

}  // namespace

metrics::VisitTable read_visit_table(const std::string& path, const ReadOptions& options) {
  if (!std::filesystem::exists(path)) throw Error(fmt::format("{}: no such database", path));
  OpsimDb::configure_sqlite();
  sqlite3* db = nullptr;
  // One thread reads this connection: no mutex around each of the tens of millions of column reads.
  if (sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY | SQLITE_OPEN_NOMUTEX, nullptr) != SQLITE_OK) {
    const std::string msg = db ? sqlite3_errmsg(db) : "cannot open";
    sqlite3_close(db);
    throw Error(fmt::format("cannot open database {}: {}", path, msg));
  }
  const Closer closer{db};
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
  auto opt = [&](const char* c) { return cols.count(c) ? std::string(c) : std::string("NULL"); };
  Query q;
  q.path = path;
  q.band_col = band_col;
  q.options = &options;
  q.event_of = &event_of;
  q.sql = fmt::format(
      "SELECT rowid, fieldRA, fieldDec, observationStartMJD, visitExposureTime, {}, airmass, fiveSigmaDepth, "
      "night, {}, {}, {}, {}, {}, {}, {}, {}, {} FROM observations WHERE rowid >= ?1 AND rowid <= ?2 "
      "ORDER BY rowid",
      band_col, opt("seeingFwhmEff"), opt("altitude"), opt("azimuth"), opt("slewTime"), opt("visitTime"),
      opt("solarElong"), opt("observation_reason"), opt("target_name"), opt("rotSkyPos"));
  // The rowids' range (two B-tree descents; COUNT(*) would read the whole table once more): fbsched numbers
  // its rows from 1, so it is the number of rows, and the room reserved for them (at most 25 million, a
  // century of the LSST's, up front).
  sqlite3_int64 lo = 1, hi = 0;
  {
    sqlite3_stmt* c = nullptr;
    if (sqlite3_prepare_v2(db, "SELECT min(rowid), max(rowid) FROM observations", -1, &c, nullptr) ==
            SQLITE_OK &&
        sqlite3_step(c) == SQLITE_ROW && sqlite3_column_type(c, 0) != SQLITE_NULL) {
      lo = sqlite3_column_int64(c, 0);
      hi = sqlite3_column_int64(c, 1);
    }
    sqlite3_finalize(c);
  }
  constexpr std::uint64_t kMaxReserved = 25'000'000;
  auto room = [&](sqlite3_int64 a, sqlite3_int64 b) {  // rowids in [a, b], as many rows reserved
    if (b < a) return std::size_t{0};
    return static_cast<std::size_t>(
        std::min<std::uint64_t>(static_cast<std::uint64_t>(b) - static_cast<std::uint64_t>(a),
                                kMaxReserved - 1) +
        1);
  };
  constexpr sqlite3_int64 kFirst = std::numeric_limits<sqlite3_int64>::min(),
                          kLast = std::numeric_limits<sqlite3_int64>::max();
  // A large table is read in two halves of its rowids at once, the second on a connection of its own in a
  // second thread (SQLite's decoding was most of `fbsched metrics`), and the halves joined in rowid order.
  // The rows and the messages are those of one read: the first bad row's error (the first half's before the
  // second's), the skipped rows of both with the first one's message. A table still being written to (the
  // service's) is read to whatever its end is when the second half gets there, as one read would.
  constexpr std::uint64_t kSplitRows = 200'000;
  if (hi < lo || static_cast<std::uint64_t>(hi) - static_cast<std::uint64_t>(lo) < kSplitRows) {
    read_rows(db, q, kFirst, kLast, room(lo, hi), t);
  } else {
    const sqlite3_int64 mid = lo + static_cast<sqlite3_int64>(
                                       (static_cast<std::uint64_t>(hi) - static_cast<std::uint64_t>(lo)) / 2);
    metrics::VisitTable second;
    std::exception_ptr second_error;
    std::thread worker([&] {
      try {
        sqlite3* db2 = nullptr;
        const int rc =
            sqlite3_open_v2(path.c_str(), &db2, SQLITE_OPEN_READONLY | SQLITE_OPEN_NOMUTEX, nullptr);
        const Closer closer2{db2};
        if (rc != SQLITE_OK)
          throw Error(
              fmt::format("cannot open database {}: {}", path, db2 ? sqlite3_errmsg(db2) : "cannot open"));
        read_rows(db2, q, mid + 1, kLast, room(mid + 1, hi), second);
      } catch (...) {
        second_error = std::current_exception();
      }
    });
    try {
      read_rows(db, q, kFirst, mid, room(lo, hi), t);  // room for the second half too: joined without a copy
    } catch (...) {
      worker.join();
      throw;
    }
    worker.join();
    if (second_error) std::rethrow_exception(second_error);
    t.append_columns(second);
    if (t.skipped_rows == 0) t.first_skipped = second.first_skipped;
    t.skipped_rows += second.skipped_rows;
  }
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
