#include "fbsched/astro/time.hpp"

#include <erfa.h>
#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <regex>

#include "fbsched/astro/angles.hpp"
#include "fbsched/util/error.hpp"

namespace fbsched::astro {

double parse_time_mjd(const std::string& text) {
  // A bare number is an MJD.
  {
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (!text.empty() && end == text.c_str() + text.size()) {
      if (!std::isfinite(v) || v < -100000 || v > 200000)
        throw Error(fmt::format("MJD {} is out of range", text));
      return v;
    }
  }
  static const std::regex iso(
      R"(^(\d{4})-(\d{2})-(\d{2})(?:[T ](\d{2}):(\d{2})(?::(\d{2}(?:\.\d+)?))?)?Z?$)");
  std::smatch m;
  if (!std::regex_match(text, m, iso)) {
    throw Error(fmt::format("malformed date '{}': expected an MJD or YYYY-MM-DD[THH:MM[:SS]]", text));
  }
  const int year = std::stoi(m[1]);
  const int month = std::stoi(m[2]);
  const int day = std::stoi(m[3]);
  const int hour = m[4].matched ? std::stoi(m[4]) : 0;
  const int minute = m[5].matched ? std::stoi(m[5]) : 0;
  const double second = m[6].matched ? std::stod(m[6]) : 0.0;
  double d1, d2;
  // eraDtf2d validates the calendar date and the time of day (allowing a leap second at 23:59:60).
  // Status +2 means the seconds run past the end of that UTC day: 23:59:60 exists only on a day that ends
  // with a leap second.
  const int status = eraDtf2d("UTC", year, month, day, hour, minute, second, &d1, &d2);
  if (status < 0 || (status & 2) != 0) throw Error(fmt::format("impossible date '{}'", text));
  return (d1 - kMjdZeroJd) + d2;
}

std::string format_iso(double mjd_utc, int decimals) {
  int ymdf[4];
  int iy, im, id;
  const JulianDate jd = utc_jd(mjd_utc);
  if (eraD2dtf("UTC", decimals, jd.d1, jd.d2, &iy, &im, &id, ymdf) < 0) {
    return fmt::format("MJD {:.6f}", mjd_utc);
  }
  std::string out =
      fmt::format("{:04d}-{:02d}-{:02d}T{:02d}:{:02d}:{:02d}", iy, im, id, ymdf[0], ymdf[1], ymdf[2]);
  if (decimals > 0) out += fmt::format(".{:0{}d}", ymdf[3], decimals);
  return out;
}

JulianDate utc_jd(double mjd_utc) {
  return {kMjdZeroJd, mjd_utc};
}

JulianDate tai_jd(double mjd_utc) {
  JulianDate out;
  // eraUtctai handles leap seconds; dates outside its table give a warning status, which is acceptable here.
  if (eraUtctai(kMjdZeroJd, mjd_utc, &out.d1, &out.d2) < 0)
    throw Error(fmt::format("MJD {} is not a valid UTC", mjd_utc));
  return out;
}

JulianDate tt_jd(double mjd_utc) {
  const JulianDate tai = tai_jd(mjd_utc);
  JulianDate out;
  eraTaitt(tai.d1, tai.d2, &out.d1, &out.d2);
  return out;
}

JulianDate ut1_jd(double mjd_utc, double dut1_s) {
  JulianDate out;
  if (eraUtcut1(kMjdZeroJd, mjd_utc, dut1_s, &out.d1, &out.d2) < 0)
    throw Error(fmt::format("MJD {} is not a valid UTC", mjd_utc));
  return out;
}

}  // namespace fbsched::astro
