// The next-visit service (issue 15) in-process on a free loopback port: every endpoint, every kind of bad
// request (a 4xx with a one-line JSON error naming the field, the database unchanged), a visit reported twice
// stored once, resuming a database `simulate` wrote, and the replay client through it giving the simulated
// survey visit for visit.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <httplib.h>

#include <nlohmann/json.hpp>
#include <thread>

#include "common/db_rows.hpp"
#include "common/scratch.hpp"
#include "fbsched/io/config.hpp"
#include "fbsched/io/model_config.hpp"
#include "fbsched/io/survey_model.hpp"
#include "fbsched/ops/http_server.hpp"
#include "fbsched/ops/replay.hpp"
#include "fbsched/ops/service.hpp"
#include "fbsched/sim/simulator.hpp"
#include "fbsched/util/error.hpp"
#include "service_fixture.hpp"

namespace fbsched::ops {
namespace {

using fbsched::test::rows;
using nlohmann::json;

TEST(Service, NextAnswersTheSameTwiceAndObservedIsStoredOnce) {
  const std::string db = fbsched::test::scratch("survey.db");
  Running s(db);
  const Moment m = first_moment();
  EXPECT_EQ(s.get("/v1/health").second["ok"], true);
  const auto [status, a] = s.post("/v1/next", next_body(m), nullptr);  // reading needs no token
  ASSERT_EQ(status, 200) << a.dump();
  ASSERT_FALSE(a["visit"].is_null()) << a.dump();
  const json& v = a["visit"];
  for (const char* k : {"fieldRA", "fieldDec", "band", "visitExposureTime", "numExposures", "rotSkyPos",
                        "scheduler_note", "target_name", "expected_slew_s", "expected_m5", "decision_id"})
    EXPECT_TRUE(v.contains(k)) << k;
  EXPECT_GT(v["expected_m5"].get<double>(), 20.0);
  for (const char* k : {"kind", "theta", "basis_functions", "chosen", "candidates", "excluded"})
    EXPECT_TRUE(a["explanation"].contains(k)) << k;
  EXPECT_EQ(s.post("/v1/next", next_body(m), nullptr).second, a);  // asking twice: the same answer

  const double t = m.mjd + 40.0 / 86400.0;
  json report = {{"id", "visit-1"},
                 {"decision_id", v["decision_id"]},
                 {"visit",
                  {{"observationStartMJD", t},
                   {"fieldRA", v["fieldRA"]},
                   {"fieldDec", v["fieldDec"]},
                   {"band", v["band"]},
                   {"fiveSigmaDepth", 24.1},
                   {"seeingFwhm500", 0.7}}}};
  const auto [st1, r1] = s.post("/v1/observed", report.dump());
  ASSERT_EQ(st1, 200) << r1.dump();
  EXPECT_EQ(r1["stored"], true);
  EXPECT_EQ(r1["observationId"], 0);
  const auto [st2, r2] = s.post("/v1/observed", report.dump());  // a retry after a timeout
  EXPECT_EQ(st2, 200);
  EXPECT_EQ(r2["stored"], false);
  EXPECT_EQ(r2["observationId"], 0);
  // Committed: another reader sees it.
  EXPECT_EQ(rows(db, "SELECT fiveSigmaDepth, seeingFwhm500, observation_reason FROM observations"),
            (std::vector<std::string>{"24.1|0.7|" + a["explanation"]["kind"].get<std::string>()}));
  const auto [st3, status_j] = s.get("/v1/status");
  EXPECT_EQ(st3, 200);
  EXPECT_EQ(status_j["visits"], 1);
  EXPECT_EQ(status_j["theta"].size(), 6u);
  EXPECT_EQ(status_j["config_hash"].get<std::string>().size(), 16u);
  const auto [st4, ex] = s.get("/v1/explain/0");
  EXPECT_EQ(st4, 200);
  EXPECT_EQ(ex["kind"], a["explanation"]["kind"]);
  EXPECT_EQ(ex["chosen"]["cell"], a["explanation"]["chosen"]["cell"]);
  // The next decision starts from the visit.
  const auto [st5, b] = s.post("/v1/next", next_body(m, 80.0), nullptr);
  EXPECT_EQ(st5, 200);
  EXPECT_NE(b["visit"]["decision_id"], a["visit"]["decision_id"]);
}

TEST(Service, BadRequestsGetAFourHundredNamingTheFieldAndChangeNothing) {
  const std::string db = fbsched::test::scratch("survey.db");
  Running s(db);
  const Moment m = first_moment();
  struct Case {
    const char* name;
    const char* path;
    std::string body;
    int status;
    const char* message;
    const char* token = kToken;
  };
  const json tel = m.telescope;
  auto visit = [&](json extra) {
    json v = {{"observationStartMJD", m.mjd}, {"fieldRA", 10.0}, {"fieldDec", -30.0}, {"band", "r"}};
    for (auto it = extra.begin(); it != extra.end(); ++it) v[it.key()] = it.value();
    return json{{"id", "x"}, {"visit", v}}.dump();
  };
  const std::vector<Case> cases = {
      {"malformed JSON", "/v1/next", "{\"mjd\": 6", 400, "malformed JSON"},
      // Found by fuzz/fuzz_service.cpp: a number beyond double's range was a 500.
      {"number out of range", "/v1/next", "{\"mjd\": 1e400}", 400, "malformed JSON: number overflow"},
      {"invalid UTF-8", "/v1/next", "{\"mjd\": \"\xff\xfe\"}", 400, "malformed JSON"},
      {"not an object", "/v1/next", "[1, 2]", 400, "the body must be a JSON object"},
      {"missing time", "/v1/next", json{{"telescope", tel}}.dump(), 400, "field 'mjd': required"},
      {"missing telescope", "/v1/next", json{{"mjd", m.mjd}}.dump(), 400, "field 'telescope': required"},
      {"time as text", "/v1/next", json{{"mjd", "soon"}, {"telescope", tel}}.dump(), 400,
       "field 'mjd': expected a number, got text"},
      {"bad ISO time", "/v1/next", json{{"time", "2025-13-45"}, {"telescope", tel}}.dump(), 400,
       "field 'time'"},
      {"altitude out of range", "/v1/next",
       json{{"mjd", m.mjd}, {"telescope", {{"alt_deg", 95}, {"az_deg", 10}}}}.dump(), 400,
       "field 'telescope.alt_deg': 95 is out of range"},
      {"unknown band", "/v1/next",
       json{{"mjd", m.mjd}, {"telescope", {{"alt_deg", 45}, {"az_deg", 10}, {"band", "q"}}}}.dump(), 400,
       "field 'telescope.band': unknown band 'q'"},
      {"band not loaded", "/v1/next",
       json{{"mjd", m.mjd},
            {"telescope", {{"alt_deg", 45}, {"az_deg", 10}, {"band", "u"}, {"loaded", "grizy"}}}}
           .dump(),
       400, "field 'telescope.band'"},
      {"unknown field", "/v1/next", json{{"mjd", m.mjd}, {"telescope", tel}, {"colour", 1}}.dump(), 400,
       "field 'colour': unknown field"},
      {"cloud out of range", "/v1/next",
       json{{"mjd", m.mjd}, {"telescope", tel}, {"conditions", {{"cloud", 1.5}}}}.dump(), 400,
       "field 'conditions.cloud': 1.5 is out of range"},
      {"missing token", "/v1/observed", visit({}), 401, "missing bearer token", nullptr},
      {"wrong token", "/v1/observed", visit({}), 403, "wrong bearer token", "not-the-token"},
      {"missing id", "/v1/observed", json{{"visit", {{"fieldRA", 1}}}}.dump(), 400, "field 'id': required"},
      {"missing RA", "/v1/observed",
       json{{"id", "x"}, {"visit", {{"observationStartMJD", m.mjd}, {"fieldDec", 0}, {"band", "r"}}}}.dump(),
       400, "field 'visit.fieldRA': required"},
      {"Dec out of range", "/v1/observed", visit({{"fieldDec", -91}}), 400,
       "field 'visit.fieldDec': -91 is out of range"},
      {"unknown band reported", "/v1/observed", visit({{"band", "Y"}}), 400,
       "field 'visit.band': unknown band"},
      {"negative exposure", "/v1/observed", visit({{"visitExposureTime", -3}}), 400,
       "field 'visit.visitExposureTime'"},
      {"unknown column", "/v1/observed", visit({{"fieldRa", 3}}), 400,
       "field 'visit.fieldRa': unknown field"},
      {"outside any night", "/v1/observed", visit({{"observationStartMJD", m.mjd - 0.3}}), 422,
       "is not within a night"},
      {"oversized body", "/v1/next", std::string(20000, ' '), 413, "over the limit"},
      {"unknown endpoint", "/v1/launch", "{}", 404, "no such endpoint"},
  };
  for (const Case& c : cases) {
    const auto [status, j] = s.post(c.path, c.body, c.token);
    EXPECT_EQ(status, c.status) << c.name << ": " << j.dump();
    ASSERT_TRUE(j.contains("error")) << c.name;
    const std::string e = j["error"];
    EXPECT_NE(e.find(c.message), std::string::npos) << c.name << ": " << e;
    EXPECT_EQ(e.find('\n'), std::string::npos) << c.name;
  }
  EXPECT_EQ(rows(db, "SELECT count(*) FROM observations")[0], "0");
  // Time going backwards: a visit at t, then a question about an earlier moment.
  ASSERT_EQ(s.post("/v1/observed", visit({{"observationStartMJD", m.mjd + 0.01}})).first, 200);
  const auto [st, j] = s.post("/v1/next", next_body(m), nullptr);
  EXPECT_EQ(st, 409);
  EXPECT_NE(j["error"].get<std::string>().find("time runs one way"), std::string::npos);
  const auto [st2, j2] =
      s.post("/v1/observed", json{{"id", "y"}, {"visit", json::parse(visit({}))["visit"]}}.dump());
  EXPECT_EQ(st2, 409);
  EXPECT_EQ(s.get("/v1/explain/99").first, 404);
  EXPECT_EQ(rows(db, "SELECT count(*) FROM observations")[0], "1");
}

// Found by fuzz/fuzz_service.cpp and issue 23: asking about a later night moved the feature state on, and
// every report for tonight then got 409 "time runs one way". A question never changes the state.
TEST(Service, AskingAboutALaterNightChangesNothing) {
  const std::string db = fbsched::test::scratch("survey.db");
  Running s(db);
  const Moment m = first_moment();
  const auto [st0, before] = s.post("/v1/next", next_body(m), nullptr);
  ASSERT_EQ(st0, 200) << before.dump();
  // Thirty nights ahead, an hour after the evening.
  const auto [st, a] =
      s.post("/v1/next", json{{"mjd", m.mjd + 30.04}, {"telescope", m.telescope}}.dump(), nullptr);
  ASSERT_EQ(st, 200) << a.dump();
  ASSERT_EQ(a["night"], 30) << a.dump();
  EXPECT_EQ(s.get("/v1/status").second["night"], -1);
  // Tonight's answer is the one before, and tonight's report is stored.
  EXPECT_EQ(s.post("/v1/next", next_body(m), nullptr).second, before);
  const json v = {
      {"observationStartMJD", m.mjd + 60.0 / 86400.0}, {"fieldRA", 10.0}, {"fieldDec", -30.0}, {"band", "r"}};
  const auto [st2, b] = s.post("/v1/observed", json{{"id", "tonight"}, {"visit", v}}.dump());
  EXPECT_EQ(st2, 200) << b.dump();
  EXPECT_EQ(rows(db, "SELECT count(*) FROM observations")[0], "1");
  EXPECT_EQ(s.get("/v1/status").second["visits"], 1);
}

TEST(Service, ResumesADatabaseSimulateWroteAndRefusesAnotherConfiguration) {
  const std::string db = fbsched::test::scratch("survey.db");
  {
    const auto model = io::SurveyModel::build(io::Config());
    ASSERT_EQ(std::system((std::string(FBSCHED_CLI) + " simulate --nights 2 --quiet --out " + db).c_str()),
              0);
  }
  const std::string n = rows(db, "SELECT count(*) FROM observations")[0];
  {
    Running s(db);
    const json st = s.get("/v1/status").second;
    EXPECT_EQ(std::to_string(st["visits"].get<long>()), n);
    EXPECT_EQ(st["night"], 1);
  }
  // Another weather seed is another survey: refused, as `simulate --resume` refuses it.
  try {
    Service other(io::Config(), 2, db, NAN);
    FAIL() << "a database made with another seed was resumed";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("different configuration"), std::string::npos) << e.what();
  }
}

TEST(Service, ReplayThroughTheServiceIsTheSimulatedSurveyVisitForVisit) {
  const std::string db = fbsched::test::scratch("served.db");
  std::vector<sim::VisitRow> simulated;
  {
    const auto model = io::SurveyModel::build(io::Config());
    sim::Simulator sim(*model, 3, io::sim_params_from(model->config));
    for (int n = 0; n < 2; ++n) {
      const sim::NightResult r = sim.run_night(n);
      simulated.insert(simulated.end(), r.visits.begin(), r.visits.end());
    }
  }
  ASSERT_GT(simulated.size(), 700u);
  {
    Running s(db, 3);
    ReplayOptions o;
    o.url = "http://127.0.0.1:" + std::to_string(s.server.port());
    o.token = kToken;
    o.nights = 2;
    o.seed = 3;
    const ReplayStats st = replay(io::Config(), o);
    EXPECT_EQ(st.visits, static_cast<long>(simulated.size()));
    EXPECT_EQ(st.duplicates, 0);
  }
  ASSERT_EQ(rows(db, "SELECT count(*) FROM observations")[0], std::to_string(simulated.size()));
  for (const sim::VisitRow& v : simulated) {
    // The stored doubles equal the simulated ones exactly (17 significant digits read back as the same
    // double).
    const auto n = rows(
        db, fmt::format("SELECT count(*) FROM observations WHERE observationId = {} AND "
                        "observationStartMJD = {:.17g} AND fieldRA = {:.17g} AND fieldDec = "
                        "{:.17g} AND band = '{}' AND fiveSigmaDepth = {:.17g} AND slewTime = "
                        "{:.17g} AND rotSkyPos = {:.17g} AND airmass = {:.17g}",
                        v.id, v.mjd, v.ra_deg, v.dec_deg, v.band, v.m5, v.slew_s, v.rot_sky_deg, v.airmass));
    ASSERT_EQ(n[0], "1") << "visit " << v.id;
  }
}

}  // namespace
}  // namespace fbsched::ops
