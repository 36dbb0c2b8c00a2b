// `fbsched slew --csv`: rows echoed with slew_s and reason; options; bad rows named.
#include <gtest/gtest.h>

#include <string>

#include "cli_run.hpp"

namespace {

using fbsched::test::run;
using fbsched::test::write_temp;

TEST(CliSlew, AppendsSlewAndReason) {
  const std::string path = write_temp("moves.csv",
                                      "alt1_deg,az1_deg,band1,alt2_deg,az2_deg,band2\n"
                                      "60,10,r,60,10,r\n"
                                      "60,10,r,60,10,g\n"
                                      "60,10,r,60,350,r\n"
                                      "60,10,r,62,12,r\n"
                                      "60,10,r,10,10,r\n");
  const auto r = run("slew --csv " + path);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(r.out,
            "alt1_deg,az1_deg,band1,alt2_deg,az2_deg,band2,slew_s,reason\n"
            "60,10,r,60,10,r,2.000,\n"
            "60,10,r,60,10,g,122.000,\n"
            "60,10,r,60,350,r,13.333,\n"
            "60,10,r,62,12,r,4.782,\n"
            "60,10,r,10,10,r,,altitude 10.00 deg is below the 20.00 deg limit\n");
  // The full dome and a slower mount change the answers.
  const auto full = run("slew --dome full --csv " + path);
  EXPECT_NE(full.out.find("60,10,r,60,350,r,16.333,"), std::string::npos) << full.out;
  const auto slow = run("slew --speed-scale 40 --csv " + path);
  ASSERT_EQ(slow.status, 0);
  // 2 deg at 40 percent of (3.5, 3.5, 14) = (1.4, 1.4, 5.6) cruises: 2/1.4 + 1 + 0.25 = 2.679 s, + 3 s
  // settle.
  EXPECT_NE(slow.out.find("60,10,r,62,12,r,5.679,"), std::string::npos) << slow.out;
  // Unloaded bands are reasons.
  const auto loaded =
      run("slew --loaded ugriz --csv " + write_temp("y.csv",
                                                    "alt1_deg,az1_deg,band1,alt2_deg,az2_deg,band2\n"
                                                    "60,10,r,60,10,y\n"));
  EXPECT_NE(loaded.out.find(",,filter y is not loaded"), std::string::npos) << loaded.out;
}

TEST(CliSlew, CumulativeAzimuthColumn) {
  const auto r = run("slew --csv " + write_temp("wrap.csv",
                                                "alt1_deg,az1_deg,band1,alt2_deg,az2_deg,band2,cumaz1_deg\n"
                                                "60,240,r,60,260,r,240\n"
                                                "60,240,r,60,260,r,-120\n"));
  ASSERT_EQ(r.status, 0) << r.out;
  // The first must go the long way (340 deg: 52.8 s with settle, the dome is quicker), the second 20 deg.
  EXPECT_NE(r.out.find("60,240,r,60,260,r,240,52.821,"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("60,240,r,60,260,r,-120,13.333,"), std::string::npos) << r.out;
}

TEST(CliSlew, BadRowsAreNamed) {
  const std::string head = "alt1_deg,az1_deg,band1,alt2_deg,az2_deg,band2\n";
  const auto missing =
      run("slew --csv " + write_temp("m.csv", "alt1_deg,az1_deg,band1,alt2_deg,band2\n1,2,r,3,r\n"));
  EXPECT_EQ(missing.status, 1);
  EXPECT_NE(missing.out.find("az2_deg"), std::string::npos) << missing.out;
  const auto band = run("slew --csv " + write_temp("b.csv", head + "60,10,r,60,10,r\n60,10,r,60,10,q\n"));
  EXPECT_EQ(band.status, 1);
  EXPECT_NE(band.out.find(":3:"), std::string::npos) << band.out;
  EXPECT_NE(band.out.find("unknown band 'q'"), std::string::npos) << band.out;
  // Nothing but the one-line error is printed.
  EXPECT_EQ(band.out.find("slew_s"), std::string::npos) << band.out;
  const auto alt = run("slew --csv " + write_temp("a.csv", head + "60,10,r,95,10,r\n"));
  EXPECT_EQ(alt.status, 1);
  EXPECT_NE(alt.out.find(":2: alt2_deg 95 is out of range"), std::string::npos) << alt.out;
  const auto start = run("slew --csv " + write_temp("s.csv", head + "10,10,r,60,10,r\n"));
  EXPECT_NE(start.out.find("alt1_deg 10 is outside the mount's altitude limits"), std::string::npos)
      << start.out;
  EXPECT_EQ(run("slew --csv /nonexistent.csv").status, 1);
}

}  // namespace
