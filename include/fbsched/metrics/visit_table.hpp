#pragma once
// The visits of any OpSim-format database (ours or rubin_scheduler's), column by column, for the metrics.
#include <cstdint>
#include <string>
#include <vector>

namespace fbsched::metrics {

struct VisitTable {
  std::vector<double> ra_deg, dec_deg, mjd, exposure_s, airmass, m5, fwhm_eff, alt_deg, az_deg, slew_s,
      visit_s;
  std::vector<std::int8_t> band;  // 0..5 (u..y)
  std::vector<int> night;
  // Rows left out under ReadOptions::skip_bad_rows, and the message of the first.
  std::size_t skipped_rows = 0;
  std::string first_skipped;
  std::size_t size() const { return mjd.size(); }
};

struct ReadOptions {
  // A row with a bad value (NULL, text or non-finite where a number belongs, out of range, unknown band) is
  // an error naming its table, row and column; with skip_bad_rows it is left out and counted instead.
  bool skip_bad_rows = false;
};

// Reads the observations table, in time order. Accepts `filter` when `band` is absent; a missing needed
// column is an error naming it. Optional columns (seeingFwhmEff, altitude, azimuth, slewTime, visitTime) read
// as NaN.
VisitTable read_visit_table(const std::string& path, const ReadOptions& options = {});

}  // namespace fbsched::metrics
