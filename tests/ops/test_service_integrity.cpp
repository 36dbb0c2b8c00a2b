// Issue 23: whatever the service stores, every reader reads; a question never changes the state; a report's
// id names one visit; a decision id is one the service made; slow clients cannot stall an answer.
#include <arpa/inet.h>
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "common/db_rows.hpp"
#include "common/scratch.hpp"
#include "fbsched/astro/angles.hpp"
#include "fbsched/io/explain.hpp"
#include "fbsched/io/model_config.hpp"
#include "fbsched/io/opsim_db.hpp"
#include "fbsched/io/visit_table_reader.hpp"
#include "fbsched/ops/replay.hpp"
#include "fbsched/util/error.hpp"
#include "service_fixture.hpp"

namespace fbsched::ops {
namespace {

using fbsched::test::rows;

json report(const Moment& m, double dt_s, json extra = json::object(), const char* id = "r") {
  json v = {
      {"observationStartMJD", m.mjd + dt_s / 86400.0}, {"fieldRA", 10.0}, {"fieldDec", -30.0}, {"band", "r"}};
  for (auto it = extra.begin(); it != extra.end(); ++it) v[it.key()] = it.value();
  return json{{"id", id}, {"visit", v}};
}

// Every reader of a survey database: OpsimDb's (resume, explain), the metrics' and a restarted service.
void expect_readable_by_every_reader(const std::string& db) {
  SCOPED_TRACE(db);
  try {
    const io::OpsimDb d = io::OpsimDb::open(db, false);
    const auto visits = d.visits();
    (void)d.nights();
    (void)d.explanations();
    for (const auto& v : visits) (void)io::explain_visit(d, v.id);
    const metrics::VisitTable t = io::read_visit_table(db);
    EXPECT_EQ(t.size(), visits.size());
  } catch (const Error& e) {
    ADD_FAILURE() << "unreadable: " << e.what();
  }
  try {
    Service restarted(io::Config(), 1, db, NAN);
  } catch (const Error& e) {
    ADD_FAILURE() << "the service cannot restart on its own database: " << e.what();
  }
}

TEST(ServiceIntegrity, AnImpossibleVisitIsRefusedNamingTheFieldAndNothingIsStored) {
  const std::string db = fbsched::test::scratch("survey.db");
  {
    Running s(db);
    const Moment m = first_moment();
    struct Case {
      const char* name;
      json body;
      int status;
      const char* message;
    };
    const std::vector<Case> cases = {
        // Dec +60 and +85 never rise above 20 deg at Cerro Pachon (latitude -30.2): stored with airmass inf.
        {"below the horizon", report(m, 30, {{"fieldDec", 85.0}}), 422, "field 'visit.fieldDec'"},
        {"below the mount's limit", report(m, 30, {{"fieldDec", 60.0}}), 422, "below the mount's limit"},
        {"zero exposure", report(m, 30, {{"visitExposureTime", 0}}), 400, "field 'visit.visitExposureTime'"},
        {"negative exposure", report(m, 30, {{"visitExposureTime", -30}}), 400,
         "field 'visit.visitExposureTime'"},
        {"observationId given", report(m, 30, {{"observationId", 7}}), 400,
         "field 'visit.observationId': assigned by the service"},
        {"night given", report(m, 30, {{"night", 3}}), 400, "field 'visit.night': assigned by the service"},
        {"band and filter differ", report(m, 30, {{"filter", "g"}}), 400, "field 'visit.filter'"},
        {"garbage decision id",
         [&] {
           json r = report(m, 30);
           r["decision_id"] = "garbage";
           return r;
         }(),
         422, "field 'decision_id': 'garbage' is not a decision id this service made"},
        {"forged decision id",
         [&] {
           json r = report(m, 30);
           r["decision_id"] = "0:60980.1:10:r:survey:-1:00000000";
           return r;
         }(),
         422, "not a decision id this service made"},
    };
    for (const Case& c : cases) {
      const auto [status, j] = s.post("/v1/observed", c.body.dump());
      EXPECT_EQ(status, c.status) << c.name << ": " << j.dump();
      EXPECT_NE(j.value("error", std::string()).find(c.message), std::string::npos)
          << c.name << ": " << j.dump();
    }
    // An infinite depth cannot be sent: 1e400 is malformed JSON (a 400), never a stored inf.
    const auto [st, j] = s.post(
        "/v1/observed", fmt::format(R"({{"id": "r", "visit": {{"observationStartMJD": {:.9f}, "fieldRA": 10,
                                  "fieldDec": -30, "band": "r", "fiveSigmaDepth": 1e400}}}})",
                                    m.mjd));
    EXPECT_EQ(st, 400) << j.dump();
    EXPECT_EQ(rows(db, "SELECT count(*) FROM observations")[0], "0");
  }
  expect_readable_by_every_reader(db);
}

TEST(ServiceIntegrity, AnIdNamesOneVisitAndADecisionIdIsRecognisedAfterARestart) {
  const std::string db = fbsched::test::scratch("survey.db");
  const Moment m = first_moment();
  json decided;
  {
    Running s(db);
    ASSERT_EQ(s.post("/v1/observed", report(m, 30, {}, "a").dump()).first, 200);
    // The same id and content: a retry, stored once.
    const auto [st1, r1] = s.post("/v1/observed", report(m, 30, {}, "a").dump());
    EXPECT_EQ(st1, 200);
    EXPECT_EQ(r1["stored"], false);
    // The same id, other content: a 409 naming the difference, and the new content is not lost in silence.
    const auto [st2, r2] = s.post("/v1/observed", report(m, 30, {{"fieldRA", 11.0}}, "a").dump());
    EXPECT_EQ(st2, 409) << r2.dump();
    EXPECT_NE(r2["error"].get<std::string>().find("field 'visit.fieldRA' differs"), std::string::npos)
        << r2.dump();
    // 1 and 1.0 are the same number.
    const auto [st3, r3] = s.post("/v1/observed", report(m, 30, {{"fieldRA", 10}}, "a").dump());
    EXPECT_EQ(st3, 200) << r3.dump();
    const auto [st4, next] = s.post("/v1/next", next_body(m, 120), nullptr);
    ASSERT_EQ(st4, 200) << next.dump();
    decided = next["visit"];
    ASSERT_FALSE(decided.is_null());
  }
  {
    Running s(db);  // restarted: the decision is no longer remembered, but its id is still recognised
    json r = report(
        m, 160,
        {{"fieldRA", decided["fieldRA"]}, {"fieldDec", decided["fieldDec"]}, {"band", decided["band"]}}, "b");
    r["decision_id"] = decided["decision_id"];
    // An infinite depth cannot be sent: 1e400 is malformed JSON (a 400), never a stored inf.
    const auto [st, j] = s.post("/v1/observed", r.dump());
    ASSERT_EQ(st, 200) << j.dump();
    EXPECT_EQ(rows(db, "SELECT observation_reason FROM observations WHERE observationId = 1")[0],
              decided["kind"].get<std::string>());
  }
  expect_readable_by_every_reader(db);
}

// Issue 27: another telescope through the service: its decisions name its bands, a decided visit reported
// back is stored under that name, a band it lacks is refused, and the service restarts on its database and
// goes on deciding in the same bands. On a fixed field grid (ZTF), every decision is one of the grid's
// fields.
void another_telescope_restarts_on_its_own_database(const std::string& config, const std::string& name,
                                                    const std::set<std::string>& bands, const char* lacking) {
  const io::Config cfg = io::Config::from_file(std::string(FBSCHED_SOURCE_DIR) + "/config/" + config);
  const std::string db = fbsched::test::scratch(name + ".db");
  const Moment m = first_moment(cfg, 3.0);
  // The grid's pointings (a fixed list of fields, or HEALPix centres): a decision is one of them.
  const sky::SkyGrid grid = io::grid_from(cfg);
  auto on_grid = [&](const json& v) {
    const double ra = v["fieldRA"].get<double>(), dec = v["fieldDec"].get<double>();
    for (int c = 0; c < grid.size(); ++c)
      if (std::abs(astro::rad2deg(grid.dec_rad(c)) - dec) < 1e-6 &&
          std::abs(std::remainder(astro::rad2deg(grid.ra_rad(c)) - ra, 360.0)) < 1e-6)
        return true;
    return false;
  };
  const bool fixed = cfg["sky_grid"].text("type") == "fields";
  json decided;
  {
    Running s(db, 1, cfg);
    const auto [st, next] = s.post("/v1/next", next_body(m), nullptr);
    ASSERT_EQ(st, 200) << next.dump();
    decided = next["visit"];
    ASSERT_FALSE(decided.is_null()) << next.dump();
    EXPECT_TRUE(bands.count(decided["band"].get<std::string>())) << decided.dump();
    if (fixed) {
      EXPECT_TRUE(on_grid(decided)) << decided.dump();
    }
    json r = report(
        m, 60,
        {{"fieldRA", decided["fieldRA"]}, {"fieldDec", decided["fieldDec"]}, {"band", decided["band"]}},
        (name + "-1").c_str());
    r["decision_id"] = decided["decision_id"];
    const auto [st2, j] = s.post("/v1/observed", r.dump());
    ASSERT_EQ(st2, 200) << j.dump();
    // A band the telescope lacks is refused by name, and nothing is stored.
    const auto [st3, j3] =
        s.post("/v1/observed", report(m, 120, {{"band", lacking}}, (name + "-2").c_str()).dump());
    EXPECT_EQ(st3, 400) << j3.dump();
  }
  EXPECT_EQ(rows(db, "SELECT filter FROM observations"),
            (std::vector<std::string>{decided["band"].get<std::string>()}));
  {
    Running s(db, 1, cfg);  // restarted on its own database, with its own bands
    const auto [st, next] = s.post("/v1/next", next_body(m, 200), nullptr);
    ASSERT_EQ(st, 200) << next.dump();
    ASSERT_FALSE(next["visit"].is_null()) << next.dump();
    EXPECT_TRUE(bands.count(next["visit"]["band"].get<std::string>())) << next.dump();
    if (fixed) {
      EXPECT_TRUE(on_grid(next["visit"])) << next.dump();
    }
  }
  io::ReadOptions read;
  read.band_names = sky::BandNames::from(std::vector<std::string>(bands.begin(), bands.end()));
  EXPECT_EQ(io::read_visit_table(db, read).size(), 1u);
}

// The LCO example's Bessell B V R I, bands of its own names.
TEST(ServiceIntegrity, ABesselTelescopeRestartsOnItsOwnDatabase) {
  another_telescope_restarts_on_its_own_database("lco1m.yaml", "bvri", {"B", "V", "R", "I"}, "u");
}

// ZTF: three LSST letters, a fixed field grid and an equatorial mount.
TEST(ServiceIntegrity, ZtfRestartsOnItsOwnDatabase) {
  another_telescope_restarts_on_its_own_database("ztf.yaml", "ztf", {"g", "r", "i"}, "z");
}

// Property: whatever a client manages to store (random reports, most of them refused), every reader reads.
TEST(ServiceIntegrity, WhateverRandomReportsStoreEveryReaderReads) {
  const std::string db = fbsched::test::scratch("survey.db");
  const Moment m = first_moment();
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int stored = 0;
  {
    Running s(db);
    double t_s = 0.0;
    const char* columns[] = {"fiveSigmaDepth",    "airmass",   "seeingFwhmEff", "skyBrightness", "cloud",
                             "visitExposureTime", "rotSkyPos", "altitude",      "moonPhase",     "slewTime"};
    for (int i = 0; i < 150; ++i) {
      t_s += 40.0 * u(rng);
      json extra = {{"fieldRA", 360.0 * u(rng)},
                    {"fieldDec", -90.0 + 180.0 * u(rng)},
                    {"band", std::string(1, "ugrizy"[rng() % 6])}};
      for (int k = 0; k < 3; ++k) extra[columns[rng() % 10]] = -100.0 + 200.0 * u(rng);
      // A fresh id each time.
      json r = report(m, t_s, extra, "");
      r["id"] = fmt::format("p{}", i);
      const auto [st2, j2] = s.post("/v1/observed", r.dump());
      EXPECT_TRUE(st2 == 200 || (st2 >= 400 && st2 < 500)) << j2.dump();
      stored += st2 == 200;
    }
  }
  EXPECT_GT(stored, 0);
  expect_readable_by_every_reader(db);
}

// 100 connections that trickle one header byte every 2 s; /v1/next from another client is still answered at
// once (the README's promise). Before: unanswered for over 20 s.
TEST(ServiceIntegrity, SlowClientsDoNotStallAnAnswer) {
  const std::string db = fbsched::test::scratch("survey.db");
  Running s(db);
  const Moment m = first_moment();
  ASSERT_EQ(s.post("/v1/next", next_body(m), nullptr).first, 200);  // warm
  std::vector<int> socks;
  for (int i = 0; i < 100; ++i) {
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(s.server.port()));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ASSERT_EQ(::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof(a)), 0);
    socks.push_back(fd);
  }
  const std::string line = "POST /v1/next HTTP/1.1\r\nHost: x\r\n";
  std::vector<double> ms;
  for (std::size_t k = 0; k < 4; ++k) {
    for (int fd : socks) (void)::send(fd, &line[k], 1, MSG_NOSIGNAL);
    for (int q = 0; q < 5; ++q) {
      httplib::Client c("127.0.0.1", s.server.port());
      const auto t0 = std::chrono::steady_clock::now();
      const auto r = c.Post("/v1/next", next_body(m), "application/json");
      ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
      ASSERT_TRUE(r);
      EXPECT_EQ(r->status, 200);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
  }
  std::sort(ms.begin(), ms.end());
  std::printf("/v1/next with 100 trickling connections: median %.2f ms, max %.2f ms\n", ms[ms.size() / 2],
              ms.back());
  // Generous for a shared machine (the figure is in the note); stalled, it was over 20 s.
  EXPECT_LT(ms.back(), 1000.0);
  for (int fd : socks) ::close(fd);
}

// A replay that starts later than the service's survey refuses; a second replay continues where the first
// stopped, never dropping a visit as "already stored".
TEST(ServiceIntegrity, ASecondReplayContinuesAndALaterStartIsRefused) {
  const std::string db = fbsched::test::scratch("survey.db");
  Running s(db);
  ReplayOptions o;
  o.url = "http://127.0.0.1:" + std::to_string(s.server.port());
  o.token = kToken;
  o.nights = 1;
  o.retry_for_s = 5;
  o.start_mjd = io::survey_start_from(io::Config()) + 30.0;
  try {
    replay(io::Config(), o);
    FAIL() << "a replay with a later start was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("the service's survey starts at"), std::string::npos) << e.what();
  }
  EXPECT_EQ(rows(db, "SELECT count(*) FROM nights")[0], "0");
  o.start_mjd = NAN;
  const ReplayStats a = replay(io::Config(), o);
  const ReplayStats b = replay(io::Config(), o);
  EXPECT_EQ(a.first_night, 0);
  EXPECT_EQ(b.first_night, 1);
  EXPECT_EQ(b.duplicates, 0);
  EXPECT_GT(b.visits, 0);
  EXPECT_EQ(rows(db, "SELECT count(*) FROM observations")[0], std::to_string(a.visits + b.visits));
}

}  // namespace
}  // namespace fbsched::ops

namespace fbsched::ops {
namespace {

// A service that cannot bind (the port in use) leaves no database behind: it binds before it creates one.
TEST(ServiceIntegrity, APortInUseLeavesNoDatabase) {
  const std::string db = fbsched::test::scratch("first.db");
  Running s(db);
  const std::string other = fbsched::test::scratch("second.db");
  const std::string cmd = fmt::format("{} serve --db {} --listen 127.0.0.1:{} --quiet 2>/dev/null",
                                      FBSCHED_CLI, other, s.server.port());
  EXPECT_NE(std::system(cmd.c_str()), 0);
  EXPECT_FALSE(std::filesystem::exists(other));
  EXPECT_FALSE(std::filesystem::exists(other + "-wal"));
}

}  // namespace
}  // namespace fbsched::ops
