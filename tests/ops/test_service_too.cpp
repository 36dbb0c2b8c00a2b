// Targets of opportunity through the service (issue 26): after POST /v1/too the next /v1/next that can
// observe a tile returns its follow-up; the event is kept in the database, so a restarted service still
// follows it up; a retry is stored once, another event under the same id and a map file name are refused.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "common/db_rows.hpp"
#include "common/scratch.hpp"
#include "service_fixture.hpp"

namespace fbsched::ops {
namespace {

using fbsched::test::rows;

TEST(ServiceToo, AnEventPostedIsFollowedUpByTheNextDecisionAndSurvivesARestart) {
  const std::string db = fbsched::test::scratch("too.db");
  const Moment m = first_moment();
  json event;
  {
    Running s(db);
    // Where the policy would look now is up; the event a little north of it.
    const auto [st0, a] = s.post("/v1/next", next_body(m), nullptr);
    ASSERT_EQ(st0, 200) << a.dump();
    ASSERT_NE(a["visit"]["kind"], "too");
    event = {{"id", "GW-S1"},
             {"mjd", m.mjd - 0.001},
             {"ra_deg", a["visit"]["fieldRA"]},
             {"dec_deg", a["visit"]["fieldDec"].get<double>() + 3.0},
             {"radius_deg", 1.0},
             {"sequence", "gw_case_bc"},
             {"kind", "GW_case_B"}};
    EXPECT_EQ(s.post("/v1/too", event.dump(), nullptr).first, 401);  // a write needs the token
    const auto [st1, r1] = s.post("/v1/too", event.dump());
    ASSERT_EQ(st1, 200) << r1.dump();
    EXPECT_EQ(r1["stored"], true);
    EXPECT_GE(r1["tiles"].get<int>(), 1);
    EXPECT_EQ(r1["visits_planned"].get<long>(), r1["tiles"].get<long>() * 15);  // gri x3 + ri x3
    EXPECT_NE(r1["outlook"].get<std::string>().find("observable"), std::string::npos) << r1.dump();
    EXPECT_EQ(r1["outlook"].get<std::string>().find("never"), std::string::npos) << r1.dump();
    const auto [st2, r2] = s.post("/v1/too", event.dump());  // a retry: stored once
    EXPECT_EQ(st2, 200);
    EXPECT_EQ(r2["stored"], false);
    json other = event;
    other["radius_deg"] = 2.0;
    EXPECT_EQ(s.post("/v1/too", other.dump()).first, 409);
    json file = {{"id", "MAP1"}, {"mjd", m.mjd}, {"map", "/etc/passwd"}, {"sequence", "gw_case_bc"}};
    const auto [st3, r3] = s.post("/v1/too", file.dump());
    EXPECT_EQ(st3, 422);
    EXPECT_NE(r3["error"].get<std::string>().find("not a file name"), std::string::npos) << r3.dump();
    json bad = event;
    bad["id"] = "GW-S2";
    bad["sequence"] = "nope";
    const auto [st4, r4] = s.post("/v1/too", bad.dump());
    EXPECT_EQ(st4, 422);
    EXPECT_NE(r4["error"].get<std::string>().find("event GW-S2: unknown sequence"), std::string::npos);
    EXPECT_EQ(s.get("/v1/status").second["too_events"], 1);

    // The next decision is the follow-up, in one of the step's bands, with its exposure.
    const auto [st5, b] = s.post("/v1/next", next_body(m), nullptr);
    ASSERT_EQ(st5, 200) << b.dump();
    ASSERT_EQ(b["visit"]["kind"], "too") << b.dump();
    EXPECT_EQ(b["visit"]["target_name"], "GW-S1");
    const std::string band = b["visit"]["band"];
    EXPECT_TRUE(band == "g" || band == "r" || band == "i") << band;
    EXPECT_DOUBLE_EQ(b["visit"]["visitExposureTime"].get<double>(), 30.0);
    const json report = {{"id", "v1"},
                         {"decision_id", b["visit"]["decision_id"]},
                         {"visit",
                          {{"observationStartMJD", m.mjd + 60.0 / 86400.0},
                           {"fieldRA", b["visit"]["fieldRA"]},
                           {"fieldDec", b["visit"]["fieldDec"]},
                           {"band", band},
                           {"visitExposureTime", 30.0}}}};
    const auto [st6, r6] = s.post("/v1/observed", report.dump());
    ASSERT_EQ(st6, 200) << r6.dump();
  }
  EXPECT_EQ(rows(db, "SELECT observation_reason, target_name FROM observations"),
            std::vector<std::string>{"too_gw_case_bc|GW-S1"});
  EXPECT_EQ(rows(db, "SELECT id, source, sequence, kind FROM too_events"),
            std::vector<std::string>{"GW-S1|service|gw_case_bc|GW_case_B"});
  // Restarted: the event is back from the database and its follow-up goes on (another tile or band).
  Running s(db);
  EXPECT_EQ(s.get("/v1/status").second["too_events"], 1);
  const auto [st7, c] = s.post("/v1/next", next_body(m, 120.0), nullptr);
  ASSERT_EQ(st7, 200) << c.dump();
  EXPECT_EQ(c["visit"]["kind"], "too") << c.dump();
  EXPECT_EQ(c["visit"]["target_name"], "GW-S1");
}

// GET /v1/prenight: tonight's forecast from the survey so far, for an operator; bad parameters get a 4xx.
TEST(ServicePrenight, TonightsForecastFromTheSurveySoFar) {
  const std::string db = fbsched::test::scratch("prenight.db");
  Running s(db);
  const auto [st, f] = s.get("/v1/prenight?night=0&realisations=2");
  ASSERT_EQ(st, 200) << f.dump();
  EXPECT_EQ(f["night"], 0);
  EXPECT_EQ(f["runs"].size(), 2u);
  EXPECT_FALSE(f["hours"].empty());
  EXPECT_GT(f["visits"]["median"].get<double>(), 0.0);
  EXPECT_EQ(s.get("/v1/prenight").first, 400);
  EXPECT_EQ(s.get("/v1/prenight?night=tonight").first, 422);
  EXPECT_EQ(s.get("/v1/prenight?night=0&realisations=99").first, 422);
  EXPECT_EQ(s.get("/v1/prenight?night=0&realisations=-1").first, 422);
  EXPECT_EQ(rows(db, "SELECT count(*) FROM observations")[0], "0");  // a read changes nothing
}

}  // namespace
}  // namespace fbsched::ops
