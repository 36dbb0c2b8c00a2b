#pragma once
// Time: MJD (UTC) at the edges; TAI, TT and UT1 as two-part Julian Dates for ERFA.
#include <string>

namespace fbsched::astro {

// A two-part Julian Date (ERFA convention: jd = d1 + d2).
struct JulianDate {
  double d1 = 0.0;
  double d2 = 0.0;
};

// Parses an MJD ("60980.5") or an ISO 8601 UTC date ("2025-11-01", "2025-11-01T03:00:00", with optional
// fractional seconds and a trailing Z). Throws Error naming the text when malformed or impossible.
double parse_time_mjd(const std::string& text);

// Formats an MJD (UTC) as ISO 8601 "YYYY-MM-DDTHH:MM:SS.sss".
std::string format_iso(double mjd_utc, int decimals = 0);

// UTC as an ERFA two-part JD (d1 = MJD zero point).
JulianDate utc_jd(double mjd_utc);
JulianDate tai_jd(double mjd_utc);
JulianDate tt_jd(double mjd_utc);
// UT1 = UTC + dut1 (dut1_s from the configuration; 0 when no IERS table is given).
JulianDate ut1_jd(double mjd_utc, double dut1_s);

}  // namespace fbsched::astro
