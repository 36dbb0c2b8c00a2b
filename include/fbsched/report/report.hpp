#pragma once
// The survey report: DIR/index.html with the metrics tables and PNG figures (co-added depth maps per band
// with region outlines, depth histograms per region, pair-fraction map, alt/az density per band, visits per
// night, airmass and seeing histograms). Self-contained: opens offline with no external resources.
#include <string>
#include <vector>

#include "fbsched/io/visit_table_reader.hpp"
#include "fbsched/metrics/metrics.hpp"

namespace fbsched::report {

struct ReportOptions {
  // The co-added depth maps of every band on one colour scale (the 2nd-98th percentile over all bands)
  // instead of one per band.
  bool same_scale = false;
  // The figures' format: png (default), svg or pdf (vector, for papers; the page links PDFs).
  std::string format = "png";
};

// Writes the report of the database at db_path into out_dir (created if needed); returns the files written.
std::vector<std::string> write_report(const std::string& db_path, const std::string& out_dir,
                                      const metrics::MetricsParams& params, const io::ReadOptions& read = {},
                                      const ReportOptions& options = {});

}  // namespace fbsched::report
