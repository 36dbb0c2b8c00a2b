#include <gtest/gtest.h>

#include "fbsched/astro/time.hpp"
#include "fbsched/util/error.hpp"

namespace fbsched::astro {
namespace {

TEST(Time, ParsesIsoDatesAndMjds) {
  EXPECT_DOUBLE_EQ(parse_time_mjd("2025-11-01"), 60980.0);
  EXPECT_DOUBLE_EQ(parse_time_mjd("2025-11-01T12:00:00"), 60980.5);
  EXPECT_DOUBLE_EQ(parse_time_mjd("2025-11-01T03:00"), 60980.125);
  EXPECT_NEAR(parse_time_mjd("2025-11-01 03:00:00.5Z"), 60980.125 + 0.5 / 86400.0, 1e-9);
  EXPECT_DOUBLE_EQ(parse_time_mjd("60980.5"), 60980.5);
  // J2000.0 = 2000-01-01T12:00 TT; in UTC the MJD is 51544.5 exactly.
  EXPECT_DOUBLE_EQ(parse_time_mjd("2000-01-01T12:00:00"), 51544.5);
}

TEST(Time, RejectsMalformedAndImpossibleDates) {
  EXPECT_THROW(parse_time_mjd("yesterday"), Error);
  EXPECT_THROW(parse_time_mjd("2025-13-01"), Error);
  EXPECT_THROW(parse_time_mjd("2025-02-30"), Error);
  EXPECT_THROW(parse_time_mjd("2025-11-01T25:00:00"), Error);
  EXPECT_THROW(parse_time_mjd(""), Error);
  EXPECT_THROW(parse_time_mjd("1e9"), Error);
}

TEST(Time, TimeScales) {
  // TT - UTC = 32.184 s + 37 leap seconds since 2017 (IERS Bulletin C).
  const JulianDate tt = tt_jd(60980.5);
  EXPECT_NEAR(((tt.d1 - 2400000.5) + tt.d2 - 60980.5) * 86400.0, 69.184, 1e-6);
  const JulianDate tai = tai_jd(60980.5);
  EXPECT_NEAR(((tai.d1 - 2400000.5) + tai.d2 - 60980.5) * 86400.0, 37.0, 1e-6);
  const JulianDate ut1 = ut1_jd(60980.5, 0.25);
  EXPECT_NEAR(((ut1.d1 - 2400000.5) + ut1.d2 - 60980.5) * 86400.0, 0.25, 1e-6);
}

TEST(Time, FormatsIso) {
  EXPECT_EQ(format_iso(60980.5), "2025-11-01T12:00:00");
  EXPECT_EQ(format_iso(60980.125, 1), "2025-11-01T03:00:00.0");
  for (double m : {51544.5, 60980.0, 61234.567891}) EXPECT_NEAR(parse_time_mjd(format_iso(m, 3)), m, 1e-8);
}

}  // namespace
}  // namespace fbsched::astro
