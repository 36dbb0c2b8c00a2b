#include "fbsched/ops/replay.hpp"

#include <fmt/format.h>
#include <httplib.h>

#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <string_view>
#include <thread>

#include "fbsched/io/model_config.hpp"
#include "fbsched/io/survey_model.hpp"
#include "fbsched/sim/record_columns.hpp"
#include "fbsched/sim/simulator.hpp"
#include "fbsched/util/error.hpp"

namespace fbsched::ops {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

// The visit as the telescope reports it: every OpSim column but those the service assigns.
json visit_json(const sim::VisitRow& v) {
  json j;
  sim::for_each_column([&](const char* name, auto get) {
    if (std::string_view(name) != "observationId" && std::string_view(name) != "night") j[name] = get(v);
  });
  return j;
}

scheduler::DecisionKind kind_from(const std::string& s) {
  if (s == "survey") return scheduler::DecisionKind::survey;
  if (s == "pair") return scheduler::DecisionKind::pair;
  if (s == "deep_drilling") return scheduler::DecisionKind::deep_drilling;
  if (s == "twilight_near_sun") return scheduler::DecisionKind::twilight_near_sun;
  throw Error(fmt::format("the service answered an unknown decision kind '{}'", s));
}

class Caller {
 public:
  Caller(const ReplayOptions& o, ReplayStats& st) : o_(o), st_(st), client_(o.url) {
    if (!client_.is_valid()) throw Error(fmt::format("--url {}: not an http URL", o.url));
    client_.set_connection_timeout(2, 0);
    client_.set_read_timeout(30, 0);
    client_.set_keep_alive(true);
    client_.set_tcp_nodelay(true);
    if (!o.token.empty()) client_.set_bearer_token_auth(o.token.c_str());
  }

  // GETs path (retried as post is).
  json get(const std::string& path) { return call(path, nullptr); }

  // POSTs body to path until it gets an answer that is not a failure of the transport or the server.
  json post(const std::string& path, const json& body) { return call(path, &body); }

 private:
  json call(const std::string& path, const json* body) {
    const std::string text = body ? body->dump() : "";
    const auto t0 = Clock::now();
    for (int attempt = 0;; ++attempt) {
      ++st_.requests;
      const httplib::Result r =
          body ? client_.Post(path.c_str(), text, "application/json") : client_.Get(path.c_str());
      if (r && r->status < 500) {
        json answer;
        try {
          answer = json::parse(r->body);
        } catch (const json::parse_error&) {
          throw Error(
              fmt::format("{}{}: the service answered HTTP {} with no JSON", o_.url, path, r->status));
        }
        if (r->status >= 400)
          throw Error(fmt::format("{}{}: HTTP {}: {}", o_.url, path, r->status,
                                  answer.value("error", std::string("(no message)"))));
        return answer;
      }
      const double waited = std::chrono::duration<double>(Clock::now() - t0).count();
      if (waited > o_.retry_for_s)
        throw Error(fmt::format("{}{}: no answer for {:.0f} s ({})", o_.url, path, waited,
                                r ? fmt::format("HTTP {}", r->status) : httplib::to_string(r.error())));
      ++st_.retries;
      std::this_thread::sleep_for(std::chrono::milliseconds(std::min(50 * (attempt + 1), 500)));
    }
  }

  const ReplayOptions& o_;
  ReplayStats& st_;
  httplib::Client client_;
};

}  // namespace

ReplayStats replay(const io::Config& config, const ReplayOptions& o,
                   const std::function<void(int, long)>& progress) {
  ReplayStats st;
  const auto t0 = Clock::now();
  if (!(o.retry_for_s >= 0.0 && o.retry_for_s <= 86400.0))
    throw Error(fmt::format("--retry-for {} is out of range [0, 86400] s", o.retry_for_s));
  auto model = io::SurveyModel::build(config);
  Caller call(o, st);
  // The service's survey, continued (issue 23: a replay with a later start reported its visits under ids
  // already used, and they were dropped as "already stored"; one on a new database wrote the nights before
  // its start as cloudy). The replay plays the service's survey from the night after its latest report.
  const json status = call.get("/v1/status");
  const double service_start = status.at("survey_start_mjd").get<double>();
  if (std::isfinite(o.start_mjd) && std::fabs(o.start_mjd - service_start) > 1.0 / 86400.0)
    throw Error(
        fmt::format("--start MJD {:.5f}: the service's survey starts at MJD {:.5f}; a replay plays "
                    "that survey from the night after its latest report (leave --start out)",
                    o.start_mjd, service_start));
  model->start_mjd = service_start;
  sim::SimParams sp = io::sim_params_from(config);
  sp.explanations = false;
  sim::Simulator sim(*model, o.seed, sp);
  const int first =
      status.at("last_visit_mjd").is_null() ? 0 : sim.night_of(status.at("last_visit_mjd").get<double>()) + 1;
  st.first_night = first;
  for (int night = first; night < first + o.nights; ++night) {
    if (sim.begin_night(night)) {
      while (sim.advance()) {
        const observatory::TelescopeState& t = sim.telescope();
        std::string loaded;
        for (int b = 0; b < sky::kNumBands; ++b)
          if (t.loaded & (1u << b)) loaded += model->observatory.params().band_names[b];
        json tel = {{"alt_rad", t.alt_rad},
                    {"az_rad", t.az_rad},
                    {"cum_az_rad", t.cumaz_rad},
                    {"rot_tel_rad", t.rot_tel_rad},
                    {"loaded", loaded}};
        tel["band"] = t.band >= 0 ? json(model->observatory.params().band_names.str(t.band)) : json(nullptr);
        const json answer = call.post("/v1/next", {{"mjd", sim.now_mjd()}, {"telescope", tel}});
        scheduler::Decision d;
        const json& v = answer.at("visit");
        if (!v.is_null()) {
          d.kind = kind_from(v.at("kind").get<std::string>());
          d.cell = v.at("cell").get<int>();
          d.band = model->observatory.params().band_names.index(v.at("band").get<std::string>());
          d.ra_rad = v.at("ra_rad").get<double>();
          d.dec_rad = v.at("dec_rad").get<double>();
          d.dd_field = v.at("dd_field").get<int>();
          d.note = v.at("scheduler_note").get<std::string>();
        }
        if (!sim.execute(d)) continue;
        const sim::VisitRow& row = sim.night_so_far().visits.back();
        // An id of the visit itself (seed, time, band): a retry has the same, another visit never does.
        json report = {{"id", fmt::format("replay-{}-{:.9f}-{}", o.seed, row.mjd, row.band)},
                       {"visit", visit_json(row)}};
        if (v.contains("decision_id")) report["decision_id"] = v["decision_id"];
        const json stored = call.post("/v1/observed", report);
        ++st.visits;
        if (!stored.value("stored", true)) ++st.duplicates;
      }
    }
    sim.end_night();
    if (progress) progress(night - first, st.visits);
  }
  st.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  return st;
}

}  // namespace fbsched::ops
