#pragma once
// The reader of any OpSim-format database's observations table (ours or rubin_scheduler's) into the metrics'
// column table, with the column rules every reader and writer share (sim/record_rules.hpp).
#include <string>

#include "fbsched/metrics/visit_table.hpp"
#include "fbsched/sky/bands.hpp"

namespace fbsched::io {

struct ReadOptions {
  // A row with a bad value (NULL, text or non-finite where a number belongs, out of range, unknown band) is
  // an error naming its table, row and column; with skip_bad_rows it is left out and counted instead.
  bool skip_bad_rows = false;
  // The telescope's bands (the run's band_names): the filter column is read against them.
  sky::BandNames band_names;
};

// Reads the observations table, in time order. Accepts `filter` when `band` is absent; a missing needed
// column is an error naming it. Optional columns (seeingFwhmEff, altitude, azimuth, slewTime, visitTime) read
// as NaN.
metrics::VisitTable read_visit_table(const std::string& path, const ReadOptions& options = {});

}  // namespace fbsched::io
