#pragma once
// The service in-process on a free loopback port, and the moments to ask it about, for the service tests.
#include <gtest/gtest.h>
#include <httplib.h>

#include <cmath>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "fbsched/io/config.hpp"
#include "fbsched/io/model_config.hpp"
#include "fbsched/io/survey_model.hpp"
#include "fbsched/ops/http_server.hpp"
#include "fbsched/ops/service.hpp"
#include "fbsched/sim/simulator.hpp"

namespace fbsched::ops {

using nlohmann::json;

inline constexpr const char* kToken = "a-test-token-42";

// A service on db, served on a free port until the object goes.
struct Running {
  explicit Running(const std::string& db, std::uint64_t seed = 1, io::Config config = io::Config())
      : service(config, seed, db, NAN), server(service, options()) {
    server.bind();
    thread = std::thread([this] { server.serve(); });
    client = std::make_unique<httplib::Client>("127.0.0.1", server.port());
    client->set_read_timeout(30, 0);
  }
  ~Running() {
    server.stop();
    thread.join();
  }
  static ServerOptions options() {
    ServerOptions o;
    o.port = 0;
    o.token = kToken;
    o.log = false;
    o.max_body_bytes = 16 * 1024;
    return o;
  }
  std::pair<int, json> post(const std::string& path, const std::string& body, const char* token = kToken) {
    httplib::Headers h;
    if (token) h.emplace("Authorization", std::string("Bearer ") + token);
    const auto r = client->Post(path.c_str(), h, body, "application/json");
    EXPECT_TRUE(r) << path;
    return {r->status, json::parse(r->body)};
  }
  std::pair<int, json> get(const std::string& path) {
    const auto r = client->Get(path.c_str());
    EXPECT_TRUE(r) << path;
    return {r->status, json::parse(r->body)};
  }
  Service service;
  HttpServer server;
  std::thread thread;
  std::unique_ptr<httplib::Client> client;
};

// A moment inside night 0 with the dome open, and the telescope parked as the night loop parks it.
struct Moment {
  double mjd;
  json telescope;
};
// hours_left: the first moment with at least that much of the night still to come (a pair's first visit
// needs its window before the night ends).
inline Moment first_moment(const io::Config& config = io::Config(), double hours_left = 0.0) {
  const auto model = io::SurveyModel::build(config);
  sim::Simulator s(*model, 1, io::sim_params_from(model->config));
  for (int n = 0;; ++n) {
    if (s.begin_night(n) && s.advance() && (s.night_end_mjd() - s.now_mjd()) * 24.0 >= hours_left) {
      const auto& t = s.telescope();
      Moment m{s.now_mjd(), {{"alt_rad", t.alt_rad}, {"az_rad", t.az_rad}, {"cum_az_rad", t.cumaz_rad}}};
      s.end_night();
      return m;
    }
    s.end_night();
  }
}

inline std::string next_body(const Moment& m, double dt_s = 0.0) {
  return json{{"mjd", m.mjd + dt_s / 86400.0}, {"telescope", m.telescope}}.dump();
}

}  // namespace fbsched::ops
