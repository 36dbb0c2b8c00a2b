// What an operator reads from the service (issue 28): /v1/next gives the target's alt/az, the rotator angle
// and until when the answer holds; /v1/status gives tonight's twilights, the filters loaded, the
// deep-drilling fields' last nights and the follow-ups; the request log says when, what was asked and what
// was answered.
#include <gtest/gtest.h>

#include <chrono>
#include <nlohmann/json.hpp>

#include "common/scratch.hpp"
#include "fbsched/astro/frame.hpp"
#include "fbsched/astro/time.hpp"
#include "fbsched/io/model_config.hpp"
#include "service_fixture.hpp"

namespace fbsched::ops {
namespace {

TEST(ServiceOperator, NextSaysWhereWhenAndUntilWhen) {
  const std::string db = fbsched::test::scratch("operator.db");
  Running s(db);
  const Moment m = first_moment();
  const auto [st, a] = s.post("/v1/next", next_body(m), nullptr);
  ASSERT_EQ(st, 200) << a.dump();
  const json& v = a["visit"];
  ASSERT_FALSE(v.is_null());
  // The target's alt/az is the pointing's at the decision time (independently: the frame at that time).
  const io::Config config;
  const astro::Frame f = astro::make_frame(io::site_from(config), m.mjd);
  const astro::AltAz aa = astro::altaz_from_icrs(f, v["ra_rad"].get<double>(), v["dec_rad"].get<double>());
  EXPECT_NEAR(v["target_alt_deg"].get<double>(), astro::rad2deg(aa.alt_rad), 1e-6);
  EXPECT_NEAR(v["target_az_deg"].get<double>(), astro::rad2deg(aa.az_rad), 1e-6);
  EXPECT_GT(v["target_alt_deg"].get<double>(), 20.0);  // inside the airmass horizon
  EXPECT_TRUE(v["rotTelPos"].is_number());
  // Valid until the next conditions snapshot: after now, within the 5-minute step.
  const double until = a["valid_until_mjd"];
  EXPECT_GT(until, m.mjd);
  EXPECT_LE(until - m.mjd, 5.0 / 1440.0 + 1e-9);
  EXPECT_EQ(a["valid_until"], astro::format_iso(until));

  const auto [st2, status] = s.get("/v1/status");
  ASSERT_EQ(st2, 200);
  const json& t = status["tonight"];
  EXPECT_EQ(t["night"], 0);
  for (const char* k : {"sunset", "evening_twilight_12", "evening_twilight_18", "morning_twilight_18",
                        "morning_twilight_12", "sunrise"})
    EXPECT_TRUE(t[k].is_string()) << k;
  EXPECT_LT(t["sunset"].get<std::string>(), t["evening_twilight_12"].get<std::string>());
  EXPECT_LT(t["evening_twilight_12"].get<std::string>(), t["evening_twilight_18"].get<std::string>());
  EXPECT_EQ(t["filters_loaded"].size(), 5u);  // five of six filters in the camera
  EXPECT_TRUE(status["deep_drilling"].contains("COSMOS"));
  EXPECT_TRUE(status["deep_drilling"]["COSMOS"]["last_night_by_band"]["u"].is_null());  // nothing yet
  EXPECT_TRUE(status["too_begun"].is_array());
}

TEST(ServiceOperator, TheLogLineSaysWhenWhatAndTheAnswer) {
  const auto when = std::chrono::system_clock::from_time_t(1766275200) + std::chrono::milliseconds(42);
  const std::string next = request_log_line(
      when, "POST", "/v1/next", 200, 0.31,
      R"({"visit": {"kind": "too", "band": "r", "fieldRA": 320.5, "fieldDec": -25.25, "target_name": "GW1"}})");
  EXPECT_EQ(next, "2025-12-21T00:00:00.042Z POST /v1/next 200 0.31 ms: too r at (320.5000, -25.2500) GW1");
  EXPECT_EQ(request_log_line(when, "POST", "/v1/next", 200, 0.1,
                             R"({"visit": null, "reason": "downtime tonight"})"),
            "2025-12-21T00:00:00.042Z POST /v1/next 200 0.10 ms: no visit (downtime tonight)");
  EXPECT_EQ(
      request_log_line(when, "POST", "/v1/observed", 200, 1.0, R"({"observationId": 7, "stored": true})"),
      "2025-12-21T00:00:00.042Z POST /v1/observed 200 1.00 ms: visit 7 stored");
  EXPECT_EQ(
      request_log_line(when, "POST", "/v1/observed", 422, 0.2, R"({"error": "field 'visit.band': unknown"})"),
      "2025-12-21T00:00:00.042Z POST /v1/observed 422 0.20 ms: field 'visit.band': unknown");
  EXPECT_EQ(request_log_line(when, "GET", "/v1/health", 200, 0.01, "not json"),
            "2025-12-21T00:00:00.042Z GET /v1/health 200 0.01 ms");
}

}  // namespace
}  // namespace fbsched::ops
