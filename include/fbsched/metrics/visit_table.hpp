#pragma once
// The visits of any OpSim-format database (ours or rubin_scheduler's), column by column, for the metrics
// (read by io::read_visit_table: the metrics know nothing of SQLite).
#include <cstdint>
#include <string>
#include <vector>

namespace fbsched::metrics {

struct VisitTable {
  std::vector<double> ra_deg, dec_deg, mjd, exposure_s, airmass, m5, fwhm_eff, alt_deg, az_deg, slew_s,
      visit_s;
  std::vector<std::int8_t> band;  // 0..5 (u..y)
  std::vector<int> night;
  // observation_reason is the twilight near-Sun survey's (rubin's and fbsched's "twilight_near_sun"), and the
  // solar elongation (deg; NaN where the database has none).
  std::vector<std::uint8_t> twilight;
  std::vector<double> solar_elong_deg;
  // Rows left out under ReadOptions::skip_bad_rows, and the message of the first.
  std::size_t skipped_rows = 0;
  std::string first_skipped;
  std::size_t size() const { return mjd.size(); }
};

}  // namespace fbsched::metrics
