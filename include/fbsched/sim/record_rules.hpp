#pragma once
// One table of column rules for the survey database (issue 23: whatever is stored is readable by every
// reader). The readers (OpsimDb's, metrics::read_visit_table) refuse a value outside its column's range, and
// every writer checks a row against the same table before it is stored, so a row that went in always comes
// out. Ranges are OpSim's conventions (REFERENCE.md section 11), wide enough for any scheduler's output.
#include <array>
#include <string_view>

#include "fbsched/sim/records.hpp"

namespace fbsched::sim {

struct ColumnRule {
  std::string_view name;
  double lo, hi;
};

// MJD: 1585-01-12 to 2406-09-22, the dates fbsched's time scales and ephemerides are used for.
inline constexpr double kMinMjd = -100000.0, kMaxMjd = 200000.0;

// Numeric columns of table observations.
inline constexpr std::array<ColumnRule, 39> kVisitRules = {{
    {"observationId", 0.0, 9.2e18},
    {"fieldRA", 0.0, 360.0},
    {"fieldDec", -90.0, 90.0},
    {"observationStartMJD", kMinMjd, kMaxMjd},
    {"visitExposureTime", 0.0, 1e5},
    {"rotSkyPos", -720.0, 720.0},
    {"numExposures", 1.0, 1000.0},
    {"airmass", 0.99, 100.0},
    {"seeingFwhm500", 0.0, 100.0},
    {"seeingFwhmEff", 0.0, 100.0},
    {"seeingFwhmGeom", 0.0, 100.0},
    {"skyBrightness", 0.0, 40.0},
    {"night", 0.0, 10000000.0},
    {"slewTime", 0.0, 1e6},
    {"visitTime", 0.0, 1e6},
    {"slewDistance", 0.0, 360.0},
    {"fiveSigmaDepth", 0.0, 40.0},
    {"altitude", -90.0, 90.0},
    {"azimuth", -360.0, 720.0},
    {"paraAngle", -360.0, 360.0},
    {"cloud", 0.0, 1.0},
    {"moonAlt", -90.0, 90.0},
    {"sunAlt", -90.0, 90.0},
    {"moonAz", -360.0, 720.0},
    {"sunAz", -360.0, 720.0},
    {"moonRA", -360.0, 720.0},
    {"moonDec", -90.0, 90.0},
    {"sunRA", -360.0, 720.0},
    {"sunDec", -90.0, 90.0},
    {"moonDistance", 0.0, 180.0},
    {"solarElong", 0.0, 180.0},
    {"moonPhase", 0.0, 100.0},
    {"observationStartLST", -360.0, 720.0},
    {"cummTelAz", -1e4, 1e4},
    {"rotTelPos", -720.0, 720.0},
    // Table nights.
    {"start_mjd", kMinMjd, kMaxMjd},
    {"visits", 0.0, 100000.0},
    {"open_s", 0.0, 86400.0},
    // Table explanations: a cell or field index (-1: none); checked against the grid where it is known.
    {"cell", -1.0, 2147483647.0},
}};

// The rule of a column, by name (a name not in the table fails to compile where it is used constexpr).
constexpr const ColumnRule& rule(std::string_view name) {
  for (const ColumnRule& r : kVisitRules)
    if (r.name == name) return r;
  throw "no such column rule";  // not reached for the table's names (a compile error in a constant)
}

// A row as every reader will see it: throws Error "column C: value ..." for the first value a reader would
// refuse (not finite, out of its column's range, an unknown band, text with a NUL byte). Called by every
// writer before a row is stored.
void check_visit_row(const VisitRow& v);
void check_night_row(const NightRow& n);
void check_explanation_row(const ExplanationRow& e);

}  // namespace fbsched::sim
