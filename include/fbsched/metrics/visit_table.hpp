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
  std::size_t size() const { return mjd.size(); }
};

// Reads the observations table, in time order. Accepts `filter` when `band` is absent; a missing needed
// column is an error naming it. Optional columns (seeingFwhmEff, altitude, azimuth, slewTime, visitTime) read
// as NaN.
VisitTable read_visit_table(const std::string& path);

}  // namespace fbsched::metrics
